# Test tree: one folder per owner. Labels: unit, validation, io, e2e, fuzz, slow, repo;
# data: the tests that read files of the repository's docs/data/ (and the path check),
# which CI runs again in a copy of the tracked tree with nothing beside it.
add_subdirectory(unit)
add_subdirectory(independent)
add_subdirectory(fuzz)
add_subdirectory(xml)
add_subdirectory(csvplot)
add_subdirectory(panels)
add_subdirectory(mesh)
add_subdirectory(diagnosis)
add_subdirectory(e2e)
add_subdirectory(fe)
add_subdirectory(design)
add_subdirectory(mss)
add_subdirectory(sheet)
add_subdirectory(sheetio)
add_subdirectory(faults)
add_subdirectory(repo)
