# CMake package of the jam C library, installed by capi/install.sh as
# PREFIX/lib/cmake/jam/jam-config.cmake. find_package(jam) defines:
#   jam::jam         the shared library libjam.so, with the headers jam.h and jam.hpp
#   jam::jam_static  the static library libjam.a, with the system libraries it needs
get_filename_component(_jam_prefix "${CMAKE_CURRENT_LIST_DIR}/../../.." ABSOLUTE)

foreach(_jam_file include/jam.h lib/libjam.so lib/libjam.a)
  if(NOT EXISTS "${_jam_prefix}/${_jam_file}")
    set(jam_FOUND FALSE)
    set(jam_NOT_FOUND_MESSAGE "jam: ${_jam_prefix}/${_jam_file} is missing")
    return()
  endif()
endforeach()

include(CMakeFindDependencyMacro)
find_dependency(Threads)

if(NOT TARGET jam::jam)
  add_library(jam::jam SHARED IMPORTED)
  set_target_properties(jam::jam PROPERTIES
    IMPORTED_LOCATION "${_jam_prefix}/lib/libjam.so"
    IMPORTED_SONAME "libjam.so"
    INTERFACE_INCLUDE_DIRECTORIES "${_jam_prefix}/include")
endif()

if(NOT TARGET jam::jam_static)
  add_library(jam::jam_static STATIC IMPORTED)
  # What `cargo rustc -p jam-capi -- --print native-static-libs` lists on Linux.
  set_target_properties(jam::jam_static PROPERTIES
    IMPORTED_LOCATION "${_jam_prefix}/lib/libjam.a"
    INTERFACE_INCLUDE_DIRECTORIES "${_jam_prefix}/include"
    INTERFACE_LINK_LIBRARIES "Threads::Threads;${CMAKE_DL_LIBS};m;rt;util;gcc_s")
endif()

unset(_jam_file)
unset(_jam_prefix)
