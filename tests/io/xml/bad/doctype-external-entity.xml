<?xml version="1.0"?>
<!DOCTYPE pattern [ <!ENTITY xxe SYSTEM "file:///etc/passwd"> ]>
<pattern version="1" name="&xxe;"/>
