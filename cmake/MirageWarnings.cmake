# mirage_set_warnings(<target>): the project's warning set, -Werror when MIRAGE_WERROR is on.
function(mirage_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion -Wnon-virtual-dtor)
  if(MIRAGE_ARCH AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12's own AVX-512 intrinsics start from _mm512_undefined_ps() and warn about it in every
    # caller (GCC bug 105593); Eigen's vectorised code reaches them as soon as -march has AVX-512.
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
  endif()
  if(MIRAGE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    # Clang checks the locking annotations (ABSL_GUARDED_BY, ABSL_EXCLUSIVE_LOCKS_REQUIRED, ...
    # on absl::Mutex): a guarded member touched without its lock fails the build, with or
    # without MIRAGE_WERROR (the sanitize preset builds with clang and without it). GCC has no
    # such analysis.
    target_compile_options(${target} PRIVATE -Wthread-safety -Werror=thread-safety)
  endif()
endfunction()

# mirage_library(<name> SOURCES ... DEPS ...): a module library with alias mirage::<name>.
function(mirage_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(mirage_${name} STATIC ${ARG_SOURCES})
  add_library(mirage::${name} ALIAS mirage_${name})
  target_include_directories(mirage_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(mirage_${name} PUBLIC ${ARG_DEPS})
  mirage_set_warnings(mirage_${name})
endfunction()
