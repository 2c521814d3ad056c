# One doctest binary per component (tests/<component>/), plus the layering check.
if(IMC_BUILD_TESTS)
  foreach(component config app mesh protocol room record tracksim replica master render view replay e2e)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
      add_subdirectory(${component})
    endif()
  endforeach()
endif()

# DESIGN.md §2 dependency directions, checked over the real tree ...
add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
         -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)
# ... and shown to fail: each fixture tree holds exactly one forbidden include.
file(GLOB layering_fixtures LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/layering/*)
foreach(fixture ${layering_fixtures})
  if(IS_DIRECTORY ${fixture})
    get_filename_component(fixture_name ${fixture} NAME)
    file(READ ${fixture}/EXPECTED expected)
    string(STRIP "${expected}" expected)
    add_test(NAME layering_rejects_${fixture_name}
             COMMAND ${CMAKE_COMMAND} -DROOT=${fixture} -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)
    set_tests_properties(layering_rejects_${fixture_name} PROPERTIES
                         PASS_REGULAR_EXPRESSION "${expected}")
  endif()
endforeach()

# libFuzzer targets (clang + ASan/UBSan) for the protocol decoders, built in their own
# tree by scripts/fuzz and run for IMC_FUZZ_SECONDS each (default 5).
find_program(IMC_CLANGXX clang++)
if(IMC_BUILD_TESTS AND IMC_CLANGXX AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME protocol_fuzz COMMAND ${PROJECT_SOURCE_DIR}/scripts/fuzz ${CMAKE_BINARY_DIR}/fuzz)
  set_tests_properties(protocol_fuzz PROPERTIES LABELS fuzz TIMEOUT 900)
endif()

# Every tracked C++ file is formatted with the checked-in .clang-format (scripts/format),
# and the check rejects a file that is not (the fixture).
find_program(IMC_BASH_FOR_FORMAT bash)
if(IMC_BASH_FOR_FORMAT)
  add_test(NAME format COMMAND ${IMC_BASH_FOR_FORMAT} ${PROJECT_SOURCE_DIR}/scripts/format --check)
  add_test(NAME format_rejects_unformatted
           COMMAND ${IMC_BASH_FOR_FORMAT} ${PROJECT_SOURCE_DIR}/scripts/format --check
                   ${CMAKE_CURRENT_SOURCE_DIR}/format/unformatted.cc)
  set_tests_properties(format format_rejects_unformatted PROPERTIES LABELS lint)
  set_tests_properties(format_rejects_unformatted PROPERTIES
                       PASS_REGULAR_EXPRESSION "format: 1 file\\(s\\) not formatted")
endif()
