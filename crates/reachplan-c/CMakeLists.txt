# Builds libreachplan (cargo, release profile) and installs the libraries, the headers, a CMake
# package config (find_package(reachplan) -> reachplan::reachplan, reachplan::reachplan_static)
# and a pkg-config file:
#
#   cmake -S crates/reachplan-c -B build/reachplan-c -DCMAKE_INSTALL_PREFIX=/usr/local
#   cmake --build build/reachplan-c && cmake --install build/reachplan-c
cmake_minimum_required(VERSION 3.16)

# The version is the workspace's (root Cargo.toml).
set(REACHPLAN_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../..")
file(STRINGS "${REACHPLAN_ROOT}/Cargo.toml" REACHPLAN_VERSION_LINE REGEX "^version = \"[0-9]+\\.[0-9]+\\.[0-9]+\"")
string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" REACHPLAN_VERSION "${REACHPLAN_VERSION_LINE}")
project(reachplan VERSION ${REACHPLAN_VERSION} DESCRIPTION "Human-like reaching movements (C interface)" LANGUAGES C)

set(REACHPLAN_CARGO "cargo" CACHE STRING "The cargo executable")
set(REACHPLAN_CARGO_TARGET_DIR "${REACHPLAN_ROOT}/target" CACHE PATH "cargo's target directory")
set(REACHPLAN_BUILT "${REACHPLAN_CARGO_TARGET_DIR}/release")
set(REACHPLAN_SHARED_NAME "${CMAKE_SHARED_LIBRARY_PREFIX}reachplan${CMAKE_SHARED_LIBRARY_SUFFIX}")
set(REACHPLAN_STATIC_NAME "${CMAKE_STATIC_LIBRARY_PREFIX}reachplan${CMAKE_STATIC_LIBRARY_SUFFIX}")

add_custom_target(reachplan_cargo ALL
    COMMAND ${CMAKE_COMMAND} -E env "CARGO_TARGET_DIR=${REACHPLAN_CARGO_TARGET_DIR}"
            ${REACHPLAN_CARGO} build --release --package reachplan-c
    WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}"
    BYPRODUCTS "${REACHPLAN_BUILT}/${REACHPLAN_SHARED_NAME}" "${REACHPLAN_BUILT}/${REACHPLAN_STATIC_NAME}"
    COMMENT "cargo build --release --package reachplan-c"
    USES_TERMINAL)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(FILES "${REACHPLAN_BUILT}/${REACHPLAN_SHARED_NAME}" "${REACHPLAN_BUILT}/${REACHPLAN_STATIC_NAME}"
        DESTINATION "${CMAKE_INSTALL_LIBDIR}")
install(FILES include/reachplan.h include/reachplan.hpp DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")

set(REACHPLAN_CONFIG_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/reachplan")
configure_package_config_file(cmake/reachplanConfig.cmake.in "${CMAKE_CURRENT_BINARY_DIR}/reachplanConfig.cmake"
    INSTALL_DESTINATION "${REACHPLAN_CONFIG_DIR}"
    PATH_VARS CMAKE_INSTALL_LIBDIR CMAKE_INSTALL_INCLUDEDIR)
# 0.x releases may break the interface between minor versions.
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/reachplanConfigVersion.cmake"
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/reachplanConfig.cmake" "${CMAKE_CURRENT_BINARY_DIR}/reachplanConfigVersion.cmake"
        DESTINATION "${REACHPLAN_CONFIG_DIR}")

configure_file(cmake/reachplan.pc.in "${CMAKE_CURRENT_BINARY_DIR}/reachplan.pc" @ONLY)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/reachplan.pc" DESTINATION "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
