# Every kernel loop of the 3D hot path is vectorised: each function of OBJECT (the evaluator's
# object file) whose demangled name matches FUNCTIONS holds at least MIN_PACKED packed-double
# multiplies or fused multiply-adds (mulpd, vfmadd...pd and kin). Why a test: a value read
# through a struct under a mask, or a bool in the loop, makes GCC give a whole loop up and run it
# scalar, seven times slower, with no other symptom; that happened to the general kernel for
# five sessions (docs/performance.md, session 22). The scalar loops hold 3 such instructions,
# the vectorised ones 43 or more (SSE2 or AVX-512 alike), so the threshold is 20.
#   cmake -DOBJDUMP=objdump -DOBJECTS="a.o|b.o" -DOBJECT_NAME=evaluator.cpp.o
#         -DFUNCTIONS="sweep|candidate_span" -DMIN_PACKED=20 -P vectorised.cmake
foreach(v OBJDUMP OBJECTS OBJECT_NAME FUNCTIONS MIN_PACKED)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "vectorised.cmake: -D${v}=... is required")
  endif()
endforeach()
string(REPLACE "|" ";" objects "${OBJECTS}")
set(object "")
foreach(o IN LISTS objects)
  if(o MATCHES "${OBJECT_NAME}$")
    set(object "${o}")
  endif()
endforeach()
if(object STREQUAL "" OR NOT EXISTS "${object}")
  message(FATAL_ERROR "vectorised.cmake: no object file ending in ${OBJECT_NAME} among ${OBJECTS}")
endif()
# The listing goes through a file: file(STRINGS) splits it into lines that may hold ';' and
# brackets (a CMake list made by hand would split or merge them).
get_filename_component(listing "${object}.s" NAME)
set(listing "${CMAKE_CURRENT_BINARY_DIR}/${listing}")
execute_process(COMMAND "${OBJDUMP}" -d --no-show-raw-insn -C "${object}" OUTPUT_FILE "${listing}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "vectorised.cmake: ${OBJDUMP} failed on ${object} (${rc})")
endif()
file(STRINGS "${listing}" lines REGEX "(^[0-9a-f]+ <.*>:$)|(mulpd|f[n]?m(add|sub)[0-9]*pd)")
file(REMOVE "${listing}")
set(name "")
set(count 0)
set(checked 0)
set(failures "")
macro(finish)
  if(NOT name STREQUAL "" AND name MATCHES "${FUNCTIONS}")
    math(EXPR checked "${checked} + 1")
    if(count LESS MIN_PACKED)
      string(APPEND failures "\n  ${count} packed multiplies in ${name}")
    endif()
  endif()
endmacro()
foreach(line IN LISTS lines)
  if(line MATCHES "^[0-9a-f]+ <(.*)>:$")
    set(next "${CMAKE_MATCH_1}")  # before finish(): its MATCHES resets CMAKE_MATCH_1
    finish()
    set(name "${next}")
    set(count 0)
  elseif(line MATCHES "(mulpd|f[n]?m(add|sub)[0-9]*pd)")
    math(EXPR count "${count} + 1")
  endif()
endforeach()
finish()
if(checked EQUAL 0)
  message(FATAL_ERROR "vectorised.cmake: no function of ${object} matches '${FUNCTIONS}'")
endif()
if(NOT failures STREQUAL "")
  message(FATAL_ERROR "vectorised.cmake: kernels compiled scalar (fewer than ${MIN_PACKED} packed-double "
                      "multiplies; run the compiler with -fopt-info-vec-missed on ${OBJECT_NAME}):${failures}")
endif()
message(STATUS "vectorised.cmake: ${checked} kernels of ${OBJECT_NAME} are vectorised")
