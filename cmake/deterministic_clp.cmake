# CLP (coinor-libclp-dev) solves the equilibrium LPs of analysis/. Its static archives, and
# those of CoinUtils, are unpacked here and their calls of glibc's transcendental functions
# (pow, exp, log, log10, sin, cos, atan: glibc picks FMA or plain versions at run time, whose
# last bits differ) renamed to voussoir_clp_* (analysis/clp_math.cpp, which calls
# geometry/dmath.h). The objects go into libvoussoir.a, so that every program and the Python
# module get the same LP results on every CPU (tests/tools/determinism_test.cpp checks the
# archive's imports).
function(voussoir_deterministic_clp out_var)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/clp-objects)
  set(renames ${dir}/renames.txt)
  set(names pow exp log log10 sin cos atan)
  file(MAKE_DIRECTORY ${dir})
  set(text "")
  foreach(n ${names})
    string(APPEND text "${n} voussoir_clp_${n}\n")
  endforeach()
  file(WRITE ${renames} "${text}")
  set(objects "")
  foreach(lib Clp CoinUtils)
    find_library(VOUSSOIR_${lib}_ARCHIVE NAMES lib${lib}.a REQUIRED)
    set(sub ${dir}/${lib})
    # Unpacked once per archive and list of names: a reconfigure that finds the stamp keeps
    # the objects (and their times, so that nothing relinks).
    file(TIMESTAMP ${VOUSSOIR_${lib}_ARCHIVE} archive_time)
    set(stamp_text "${VOUSSOIR_${lib}_ARCHIVE} ${archive_time} ${names}")
    set(old_stamp "")
    if(EXISTS ${sub}.stamp)
      file(READ ${sub}.stamp old_stamp)
    endif()
    if(NOT old_stamp STREQUAL stamp_text)
      file(REMOVE_RECURSE ${sub})
      file(MAKE_DIRECTORY ${sub})
      execute_process(COMMAND ${CMAKE_AR} x ${VOUSSOIR_${lib}_ARCHIVE} WORKING_DIRECTORY ${sub}
                      RESULT_VARIABLE failed)
      if(failed)
        message(FATAL_ERROR "cannot unpack ${VOUSSOIR_${lib}_ARCHIVE}")
      endif()
      file(GLOB members ${sub}/*.o)
      foreach(o ${members})
        execute_process(COMMAND ${CMAKE_OBJCOPY} --redefine-syms=${renames} ${o}
                        RESULT_VARIABLE failed)
        if(failed)
          message(FATAL_ERROR "cannot rename the libm calls of ${o}")
        endif()
      endforeach()
      file(WRITE ${sub}.stamp "${stamp_text}")
    endif()
    file(GLOB members ${sub}/*.o)
    list(APPEND objects ${members})
  endforeach()
  set(${out_var} ${objects} PARENT_SCOPE)
endfunction()
