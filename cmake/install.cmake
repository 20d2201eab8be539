# `cmake --install build --prefix P`: the gtamp CLI and daemons (P/bin), the static libraries
# (P/lib), their public headers and the generated protobuf/DDS headers they include (P/include),
# robots, deploy files and the viewer bundle (P/share/gtamp), and a CMake package
# (P/lib/cmake/gtamp) whose targets are gtamp::<library without the gtamp_ prefix>, plus
# gtamp::planner (master + predicates + validator). README.md, "Installing and using gtamp as a
# library", describes the layout.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(GTAMP_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/gtamp)

# The MR-GTAMP planning library as one target: the search, predicates and the plan validator.
add_library(gtamp_planner INTERFACE)
target_link_libraries(gtamp_planner INTERFACE gtamp_master gtamp_predicates gtamp_validator)

set(GTAMP_EXPORTED_LIBRARIES
  gtamp_proto gtamp_dds_types
  gtamp_core gtamp_kinematics gtamp_collision gtamp_motion gtamp_problem gtamp_manipulation
  gtamp_validator gtamp_execution
  gtamp_predicates gtamp_solver gtamp_grounding gtamp_master gtamp_baselines gtamp_navigation
  gtamp_service gtamp_planner)
foreach(lib IN LISTS GTAMP_EXPORTED_LIBRARIES)
  string(REGEX REPLACE "^gtamp_" "" name ${lib})
  set_target_properties(${lib} PROPERTIES EXPORT_NAME ${name})
  # Public headers: <library folder>/include/gtamp/... -> P/include/gtamp/...
  get_target_property(dir ${lib} SOURCE_DIR)
  if(EXISTS ${dir}/include)
    install(DIRECTORY ${dir}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endforeach()

install(TARGETS ${GTAMP_EXPORTED_LIBRARIES} EXPORT gtampTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# Generated headers the public headers include ("gtamp.pb.h", "navigation.pb.h", "gtamp_ddsPubSubTypes.h").
get_target_property(proto_dir gtamp_proto BINARY_DIR)
install(DIRECTORY ${proto_dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.pb.h" PATTERN "CMakeFiles" EXCLUDE PATTERN "dds" EXCLUDE)
install(DIRECTORY ${proto_dir}/dds/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")

install(TARGETS gtamp gtamp-master gtamp-predicates gtamp-solver gtamp-grounder
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# `gtamp view` looks for the bundle next to the binary, then in ../share/gtamp.
if(TARGET gtamp_viewer)
  install(FILES ${PROJECT_BINARY_DIR}/tools/gtamp-viewer.js DESTINATION ${CMAKE_INSTALL_DATADIR}/gtamp)
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/robots/ DESTINATION ${CMAKE_INSTALL_DATADIR}/gtamp/robots)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/deploy/ DESTINATION ${CMAKE_INSTALL_DATADIR}/gtamp/deploy USE_SOURCE_PERMISSIONS)

install(EXPORT gtampTargets NAMESPACE gtamp:: DESTINATION ${GTAMP_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/gtampConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/gtampConfig.cmake
                              INSTALL_DESTINATION ${GTAMP_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/gtampConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/gtampConfig.cmake ${PROJECT_BINARY_DIR}/gtampConfigVersion.cmake
        DESTINATION ${GTAMP_INSTALL_CMAKEDIR})
