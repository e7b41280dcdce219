target_sources(magfold_lib PRIVATE mek.c linalg.c result.c)
