# Turn the text file IN into the C string VAR (default mf_pattern_schema_text) in OUT.
if(NOT DEFINED VAR)
  set(VAR mf_pattern_schema_text)
endif()
file(READ ${IN} content HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," content "${content}")
file(WRITE ${OUT} "/* generated from ${IN}; do not edit */\nextern const char ${VAR}[];\nconst char ${VAR}[] = {${content} 0x00};\n")
