target_sources(magfold_lib PRIVATE error.c alloc.c shape.c table.c)
