# One folder per service: the algorithm as a library without DDS, and (where it exists) its DDS daemon.
foreach(dir predicates solver grounding master baselines navigation service)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
