# voussoir_append_text_function(BODY NAME FILE DELIMITER [FORBIDDEN...]): appends to the
# variable BODY the C++ definition of `std::string NAME()` returning the text of FILE (empty
# when FILE is absent) as raw string literals of DELIMITER in 30 000-character pieces
# (compilers limit one literal's length). Fails when the text holds the delimiter's end or any
# of the FORBIDDEN strings (e.g. "</script" for text inlined in a page). Shared by
# embed_web_sources.cmake and embed_studio_page.cmake.
function(voussoir_append_text_function voussoir_body_var name file delimiter)
  set(out "${${voussoir_body_var}}")
  string(APPEND out "\nstd::string ${name}() {\n  std::string s;\n")
  if(EXISTS "${file}")
    file(READ "${file}" text)
    foreach(forbidden ")${delimiter}\"" ${ARGN})
      string(FIND "${text}" "${forbidden}" clash)
      if(NOT clash EQUAL -1)
        message(FATAL_ERROR "${file} contains '${forbidden}'; cannot embed it")
      endif()
    endforeach()
    string(LENGTH "${text}" length)
    set(at 0)
    while(at LESS length)
      string(SUBSTRING "${text}" ${at} 30000 piece)
      string(APPEND out "  s += R\"${delimiter}(${piece})${delimiter}\";\n")
      math(EXPR at "${at} + 30000")
    endwhile()
  endif()
  string(APPEND out "  return s;\n}\n")
  set(${voussoir_body_var} "${out}" PARENT_SCOPE)
endfunction()
