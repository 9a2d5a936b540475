# vdr_add_subdirectories([<folder>]): add_subdirectory() of every child folder of
# <folder> (default: the current source folder) that has a CMakeLists.txt, in
# name order, so that a new library, program or test folder needs no edit here.
function(vdr_add_subdirectories)
  set(base ${CMAKE_CURRENT_SOURCE_DIR})
  if(ARGC GREATER 0)
    set(base ${CMAKE_CURRENT_SOURCE_DIR}/${ARGV0})
  endif()
  file(GLOB children LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${base}/*)
  list(SORT children)
  foreach(child IN LISTS children)
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child}
       AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
      add_subdirectory(${child})
    endif()
  endforeach()
endfunction()
