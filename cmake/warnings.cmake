# preylab_warnings(target): the project's warning set; -Werror when PREYLAB_WERROR (CI) is on.
function(preylab_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)
  if(PREYLAB_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
