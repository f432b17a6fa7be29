# preylab_warnings(target): the project's warning set; -Werror when PREYLAB_WERROR (CI) is on.
function(preylab_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    # GCC 12 at -O3 reports -Wrestrict / -Wstringop-overflow / -Wmaybe-uninitialized inside
    # libstdc++'s own std::string code (GCC bugs 105329, 105651): false positives that fail
    # Release builds with -Werror. Kept on with clang (asan preset) and in Debug.
    target_compile_options(${target} PRIVATE
      $<$<CONFIG:Release>:-Wno-restrict -Wno-stringop-overflow -Wno-maybe-uninitialized>)
  endif()
  if(PREYLAB_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
