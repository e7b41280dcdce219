# Engine tests, one folder per part of engine/: mek (and its independent reimplementation),
# fe (and fe/mss), sheet, fit, design, diagnose.
add_subdirectory(mek)
add_subdirectory(fe)
add_subdirectory(sheet)
add_subdirectory(fit)
add_subdirectory(design)
add_subdirectory(diagnose)
