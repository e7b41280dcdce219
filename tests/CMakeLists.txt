# Test tree: one folder per owner. Labels: unit, validation, io, e2e, fuzz, slow.
add_subdirectory(unit)
add_subdirectory(independent)
add_subdirectory(fuzz)
add_subdirectory(xml)
add_subdirectory(csvplot)
add_subdirectory(panels)
