# Warnings on every binpick target; third-party headers come in as SYSTEM.
# BINPICK_WARNINGS_AS_ERRORS (CI turns it on) makes them errors.
option(BINPICK_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
function(binpick_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
    -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Wunused -Woverloaded-virtual
    -Wconversion -Wno-sign-conversion -Wdouble-promotion -Wformat=2
    $<$<BOOL:${BINPICK_WARNINGS_AS_ERRORS}>:-Werror>)
endfunction()
