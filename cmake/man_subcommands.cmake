# the man page's section per subcommand: `gearsim SUB --help` of each, as help2man include
# material (run at build time: cmake -DGEARSIM=... -DOUT=... -P man_subcommands.cmake)
set(_subs run ablate perturb compare modes sweep calibrate merge keys config)
set(_text "")
foreach(_sub ${_subs})
  execute_process(COMMAND ${GEARSIM} ${_sub} --help OUTPUT_VARIABLE _help RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "gearsim ${_sub} --help failed (${_rc})")
  endif()
  string(REPLACE "${GEARSIM}" "gearsim" _help "${_help}")  # the usage line names the program, not its path
  # roff: a backslash doubled, a line that starts with . or ' protected
  string(REPLACE "\\" "\\\\" _help "${_help}")
  string(REGEX REPLACE "(^|\n)([.'])" "\\1\\\\&\\2" _help "${_help}")
  string(TOUPPER "${_sub}" _up)
  string(APPEND _text "[COMMAND ${_up}]\n.nf\n${_help}.fi\n\n")
endforeach()
file(WRITE ${OUT} "${_text}")
