# isim_report_failures(TITLE): for the cmake -P test scripts; a FATAL_ERROR listing the script's
# `failures` list under TITLE when it is not empty, else a STATUS line "TITLE ok".
macro(isim_report_failures title)
  if(failures)
    list(JOIN failures "\n  " _isim_msg)
    message(FATAL_ERROR "${title}:\n  ${_isim_msg}")
  endif()
  message(STATUS "${title} ok")
endmacro()
