# The Blender add-on (tools/blender/mofa_blender, docs/blender.md) headless in
# Debian's Blender 3.4: `ctest -L blender`. run_test.sh exports a .glb of our
# rig with `mofa export`, keys two poses, draws a curve, generates and checks
# the action (tests/blender/generate_test.py); it skips (exit 77) with a
# message where Blender is absent, and fails instead under CI.
get_filename_component(MOFA_BLENDER_TEST_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
add_test(NAME blender.addon_generate
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_test.sh $<TARGET_FILE:mofa> ${MOFA_BLENDER_TEST_SOURCE_DIR})
set_tests_properties(blender.addon_generate PROPERTIES
                     LABELS blender
                     SKIP_RETURN_CODE 77
                     TIMEOUT 180
                     ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
