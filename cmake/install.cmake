# `cmake --install build --prefix P`: the libraries, their headers, the demcal executable, the
# bundled data sets and a CMake package (find_package(demcal) -> demcal::core, demcal::calib, ...),
# with the third-party dependencies found again by demcalConfig.cmake (find_dependency).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(DEMCAL_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/demcal)
# Library target -> exported name (demcal::<name>); targets another branch moved or renamed are skipped.
set(_demcal_exported)
foreach(_pair util:demcal_util core:demcal_core io:demcal_io plot:demcal_plot estimator:demcal_estimator
              calib:demcal_calib warnings:demcal_warnings)
  string(REPLACE ":" ";" _pair ${_pair})
  list(GET _pair 0 _name)
  list(GET _pair 1 _target)
  if(TARGET ${_target})
    set_target_properties(${_target} PROPERTIES EXPORT_NAME ${_name})
    list(APPEND _demcal_exported ${_target})
  endif()
endforeach()

install(TARGETS ${_demcal_exported} EXPORT demcalTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS demcal RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(_dir core/include estimator/include calib/include calib/plot/include)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${_dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/datasets/ DESTINATION ${CMAKE_INSTALL_DATADIR}/demcal/datasets
        FILES_MATCHING PATTERN "*.csv" PATTERN "*.md")

install(EXPORT demcalTargets NAMESPACE demcal:: DESTINATION ${DEMCAL_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/demcalConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/demcalConfig.cmake
                              INSTALL_DESTINATION ${DEMCAL_INSTALL_CMAKEDIR}
                              PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/demcalConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/demcalConfig.cmake ${PROJECT_BINARY_DIR}/demcalConfigVersion.cmake
        DESTINATION ${DEMCAL_INSTALL_CMAKEDIR})
