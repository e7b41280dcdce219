target_sources(magfold_lib PRIVATE error.c alloc.c memory.c clock.c shape.c table.c)
