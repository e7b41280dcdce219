target_sources(magfold_lib PRIVATE pattern.c)
