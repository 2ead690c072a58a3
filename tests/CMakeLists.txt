# One doctest binary; ctest runs each suite as its own test. Suites labelled `validation` are slow
# and left out of the default run (ctest -LE validation); run them with ctest -L validation.
# The test files mirror the library: tests/engine/ tests src/engine/, tests/observe/ src/observe/, and so on;
# the helpers they share (cli_helpers.h, engine_helpers.h, observer_helpers.h) stay here.
file(GLOB_RECURSE MILLSIM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(millsim_tests ${MILLSIM_TEST_SOURCES})
target_include_directories(millsim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(millsim_tests PRIVATE millsim_core)
target_compile_definitions(millsim_tests PRIVATE
  MILLSIM_BINARY="$<TARGET_FILE:millsim>"
  MILLSIM_SCENES_DIR="${CMAKE_SOURCE_DIR}/scenes")
if(MILLSIM_HAVE_RENDER)
  target_link_libraries(millsim_tests PRIVATE millsim_render)
  target_compile_definitions(millsim_tests PRIVATE MILLSIM_HAVE_RENDER=1)
  if(MILLSIM_HAVE_TRUETYPE)
    target_compile_definitions(millsim_tests PRIVATE MILLSIM_HAVE_TRUETYPE=1)
  endif()
endif()
add_dependencies(millsim_tests millsim)

# Fast suites (default run).
set(MILLSIM_FAST_SUITES scene theory charge cli bullet tracker impacts calibration dem health observers stability crosscheck convergence liggghts hostile checkpoint vtk liners spectrum sweep report vibration fields stl liner_mesh mesh_liner)
if(MILLSIM_HAVE_RENDER)
  list(APPEND MILLSIM_FAST_SUITES render)
endif()
# Slow suites (ctest -L validation).
set(MILLSIM_VALIDATION_SUITES validation)

foreach(suite ${MILLSIM_FAST_SUITES})
  add_test(NAME ${suite} COMMAND millsim_tests --test-suite=${suite} --no-version)
  set_tests_properties(${suite} PROPERTIES LABELS "unit" WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
endforeach()
# Under the sanitizers, leaks inside third-party libraries that millsim cannot free are suppressed (the
# file says which and why); UBSan stops at the first finding so that a test fails on it.
if(MILLSIM_SANITIZE)
  set_tests_properties(${MILLSIM_FAST_SUITES} PROPERTIES ENVIRONMENT
    "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0;UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1")
endif()
foreach(suite ${MILLSIM_VALIDATION_SUITES})
  add_test(NAME ${suite} COMMAND millsim_tests --test-suite=${suite} --no-version)
  set_tests_properties(${suite} PROPERTIES LABELS "validation" WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
endforeach()
# mainjob (ctest -L mainjob; .ci/run runs it after the README's tests, as it does bullet-system): the README's main
# job as written there, failing on a non-zero exit or a run that stopped early. It takes ~450 s of both cores alone,
# more than the rest of the default run together, so it is not in that run: with it the default run took 627-857 s
# on 2026-12-25, above the ~10 minutes the default run aims for. Labelled validation too: a long run.
add_test(NAME mainjob COMMAND millsim_tests --test-suite=mainjob --no-version)
set_tests_properties(mainjob PROPERTIES LABELS "mainjob;validation" TIMEOUT 3600 WORKING_DIRECTORY ${CMAKE_BINARY_DIR})

# python_io: python/millsim_io.py read on a real run's output (tests/python/test_millsim_io.py). The
# interpreter is the first python3 that imports numpy (PATH's, then Debian's /usr/bin/python3, where
# python3-numpy installs); -DMILLSIM_PYTHON3=PATH chooses one. Without numpy the script exits 77 and
# without any python3 the test exits 77: ctest reports it skipped, not failed.
if(NOT MILLSIM_PYTHON3)
  find_program(MILLSIM_PATH_PYTHON3 NAMES python3)
  set(MILLSIM_PYTHON3_CANDIDATES ${MILLSIM_PATH_PYTHON3} /usr/bin/python3)
  set(MILLSIM_PYTHON3 "")
  foreach(candidate ${MILLSIM_PYTHON3_CANDIDATES})
    if(candidate AND EXISTS "${candidate}")
      if(NOT MILLSIM_PYTHON3)
        set(MILLSIM_PYTHON3 "${candidate}")  # without numpy: the test skips
      endif()
      execute_process(COMMAND "${candidate}" -c "import numpy" RESULT_VARIABLE numpy_missing OUTPUT_QUIET ERROR_QUIET)
      if(numpy_missing EQUAL 0)
        set(MILLSIM_PYTHON3 "${candidate}")
        break()
      endif()
    endif()
  endforeach()
endif()
if(MILLSIM_PYTHON3)
  add_test(NAME python_io COMMAND "${MILLSIM_PYTHON3}" ${CMAKE_CURRENT_SOURCE_DIR}/python/test_millsim_io.py --millsim $<TARGET_FILE:millsim>)
  set_tests_properties(python_io PROPERTIES ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
else()
  add_test(NAME python_io COMMAND sh -c "echo 'SKIP: no python3 found'; exit 77")
endif()
set_tests_properties(python_io PROPERTIES LABELS "unit" SKIP_RETURN_CODE 77 TIMEOUT 600 WORKING_DIRECTORY ${CMAKE_BINARY_DIR})

# bullet_system_build (ctest -L bullet-system; .ci/run runs it after the README's tests): millsim built
# against Debian's libbullet-dev package reaches the default build's state hash on a short Bullet run.
add_test(NAME bullet_system_build COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DBIN=${CMAKE_BINARY_DIR}/bullet-system
         -DMILLSIM=$<TARGET_FILE:millsim> -DSCENE=${CMAKE_SOURCE_DIR}/scenes/paper/fill15.toml
         -P ${CMAKE_CURRENT_SOURCE_DIR}/bullet_system_build.cmake)
set_tests_properties(bullet_system_build PROPERTIES LABELS "bullet-system;validation" TIMEOUT 1800)
