target_sources(magfold_lib PRIVATE mek.c mek_solve.c mek_shape.c effects.c fit.c diagnose.c linalg.c result.c)
target_sources(magfold_lib PRIVATE design.c)  # inverse design (issue 4)
