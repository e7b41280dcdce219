# Turn the text file IN into the C string mf_pattern_schema_text in OUT.
file(READ ${IN} content HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," content "${content}")
file(WRITE ${OUT} "/* generated from ${IN}; do not edit */\nextern const char mf_pattern_schema_text[];\nconst char mf_pattern_schema_text[] = {${content} 0x00};\n")
