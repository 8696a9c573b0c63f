# Tests mirror the source tree; see cmake/BinpickTesting.cmake for the tier labels.
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(sim)
add_subdirectory(eval)
add_subdirectory(browser)
