find_package(GTest REQUIRED)
include(GoogleTest)

# The module rule: no Qt header below core/, stats/, parsers/, sim/.
add_test(NAME qt_free_modules COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_qt_free.cmake)
