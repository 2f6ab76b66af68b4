# Included by the `cmake -P` test scripts. granflow_csv_rows(FILE HEADER OUT): the data rows of
# the CSV file FILE (the lines not starting with #) without the first, which must be HEADER.
function(granflow_csv_rows file header out)
  file(STRINGS ${file} _rows REGEX "^[^#]")
  list(GET _rows 0 _header)
  if(NOT _header STREQUAL "${header}")
    message(FATAL_ERROR "${file}: header '${_header}', expected '${header}'")
  endif()
  list(REMOVE_AT _rows 0)
  set(${out} ${_rows} PARENT_SCOPE)
endfunction()
