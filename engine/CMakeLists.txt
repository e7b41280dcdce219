target_sources(magfold_lib PRIVATE mek.c mek_solve.c mek_shape.c linalg.c result.c)
