"""Shared harness of the end-to-end command-line tests (python3, standard library only).

    import clitest
    t = clitest.Harness(sys.argv)        # argv: MAGFOLD SOURCE_DIR WORKDIR
    code, out, err = t.run("simulate", pattern, "-o", "r.csv")
    t.check(code == 0, "simulate exits 0: " + err)
    sys.exit(t.done())
"""
import os
import resource
import subprocess


class Harness:
    def __init__(self, argv):
        self.magfold, self.src, self.work = argv[1], argv[2], argv[3]
        os.makedirs(self.work, exist_ok=True)
        self.passed = self.failed = 0

    def check(self, cond, what):
        """Count one assertion; print what failed."""
        if cond:
            self.passed += 1
        else:
            self.failed += 1
            print("FAIL:", what)

    def run(self, *args, timeout=None, address_space=None):
        """Run magfold with args in the work directory: (exit code, stdout, stderr).
        timeout: seconds, after which the run is killed and reported as exit code "timeout";
        address_space: a limit in bytes on the run's virtual memory (ulimit -v)."""
        def limit():
            resource.setrlimit(resource.RLIMIT_AS, (address_space, address_space))
        try:
            p = subprocess.run([self.magfold, *args], capture_output=True, text=True, cwd=self.work,
                               timeout=timeout, preexec_fn=limit if address_space else None)
        except subprocess.TimeoutExpired as e:
            text = [x.decode(errors="replace") if isinstance(x, bytes) else (x or "") for x in (e.stdout, e.stderr)]
            return "timeout", text[0], text[1]
        return p.returncode, p.stdout, p.stderr

    def write(self, name, text):
        """Write a file in the work directory and return its path."""
        path = os.path.join(self.work, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    def done(self):
        """Print the closing line and return the exit status."""
        print(f"{self.passed} passed, {self.failed} failed")
        return 1 if self.failed else 0
