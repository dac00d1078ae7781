add_subdirectory(support)
add_subdirectory(integration)
add_subdirectory(interop)
if(QUELL_FUZZ)
  add_subdirectory(fuzz)  # the debug preset (clang, sanitizers)
endif()
if(NOT QUELL_SANITIZE)
  add_subdirectory(bench)  # figures of optimised code: nothing to learn from them under ASan
endif()

# The rooms' wall check (cmake/QuellRooms.cmake) fails a core that links middleware, and only such a core.
add_test(NAME Rooms.ACoreThatLinksMiddlewareFailsTheConfiguration
         COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/cmake/rooms -B ${CMAKE_CURRENT_BINARY_DIR}/rooms-dirty
                 -DQUELL_SOURCE_DIR=${PROJECT_SOURCE_DIR})
set_tests_properties(Rooms.ACoreThatLinksMiddlewareFailsTheConfiguration PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "must not link middleware")
add_test(NAME Rooms.ACoreWithoutMiddlewareConfigures
         COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/cmake/rooms -B ${CMAKE_CURRENT_BINARY_DIR}/rooms-clean
                 -DQUELL_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DQUELL_ROOMS_CLEAN=ON)
set_tests_properties(Rooms.ACoreWithoutMiddlewareConfigures PROPERTIES LABELS unit)
# The campaign core's wall: a database linked through another library, or a source that does file
# I/O, fails the configuration by name; without either it configures.
foreach(case db io clean)
  add_test(NAME Rooms.TheCampaignCoreWall_${case}
           COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/cmake/rooms -B ${CMAKE_CURRENT_BINARY_DIR}/rooms-campaign-${case}
                   -DQUELL_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DQUELL_ROOMS_CLEAN=ON -DQUELL_ROOMS_CAMPAIGN=${case})
endforeach()
set_tests_properties(Rooms.TheCampaignCoreWall_db PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "a database or JSON,[ \n]+but it links SQLite::SQLite3")
set_tests_properties(Rooms.TheCampaignCoreWall_io PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "must do no file I/O")
set_tests_properties(Rooms.TheCampaignCoreWall_clean PROPERTIES LABELS unit)

# Every script the README and docs name answers --help without building or running anything.
add_test(NAME Docs.EveryDocumentedScriptAnswersHelp COMMAND ${PROJECT_SOURCE_DIR}/tests/docs-commands-check ${PROJECT_BINARY_DIR})
set_tests_properties(Docs.EveryDocumentedScriptAnswersHelp PROPERTIES LABELS unit TIMEOUT 120)

# docs/your-machine.md's worked example, as a user runs it: the loop of quell-learn and moves of
# the robot until it answers finished.
add_test(NAME Docs.TheWorkedExampleOfYourMachineRuns
         COMMAND ${PROJECT_SOURCE_DIR}/deploy/learn-example ${CMAKE_CURRENT_BINARY_DIR}/learn-example 3)
# ... and the report draws its state (the state's summary.json and recordings, as a launch's).
add_test(NAME Docs.TheWorkedExamplesStateIsDrawnByTheReport
         COMMAND ${PROJECT_BINARY_DIR}/deploy/quell-report ${CMAKE_CURRENT_BINARY_DIR}/learn-example/state)
set_tests_properties(Docs.TheWorkedExamplesStateIsDrawnByTheReport PROPERTIES LABELS integration TIMEOUT 300
                     FIXTURES_REQUIRED learn_example
                     PASS_REGULAR_EXPRESSION "report: [^\n]*/learn-example/state/report.md \\(fig-compare.png")
set_tests_properties(Docs.TheWorkedExampleOfYourMachineRuns PROPERTIES LABELS integration TIMEOUT 300
                     FIXTURES_SETUP learn_example ENVIRONMENT "QUELL_BUILD=${PROJECT_BINARY_DIR}"
                     PASS_REGULAR_EXPRESSION "quell-learn: finished after 4 recordings: the final shaper is in [^\n]*/state/shaper.toml")

# The set-up's package step against an archive that fails (stand-ins for apt, nothing fetched).
add_test(NAME SetUp.AFailedPackageFetchIsTriedAgainThenNamesTheCommandToRerun
         COMMAND ${PROJECT_SOURCE_DIR}/tests/install/ensure-packages-check ${CMAKE_CURRENT_BINARY_DIR}/ensure-packages-check)
set_tests_properties(SetUp.AFailedPackageFetchIsTriedAgainThenNamesTheCommandToRerun PROPERTIES LABELS unit TIMEOUT 60)

# cmake --install, find_package(Quell), pkg-config and the .deb, from outside (tests/install/check).
# Not under the sanitizers: an outside project does not link their runtime.
if(NOT QUELL_SANITIZE)
  add_test(NAME Install.AnOutsideProjectBuildsAgainstTheInstalledTreeAndThePackage
           COMMAND ${PROJECT_SOURCE_DIR}/tests/install/check ${PROJECT_BINARY_DIR} ${PROJECT_BINARY_DIR}/install-check)
  set_tests_properties(Install.AnOutsideProjectBuildsAgainstTheInstalledTreeAndThePackage PROPERTIES
                       LABELS integration TIMEOUT 600)
endif()
