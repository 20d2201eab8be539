# `gtamp view` in a real browser (headless Chromium; tools/install-deps.sh installs it): the
# page comes up without errors and two screenshots of a plan differ where a robot moved.
if(NOT TARGET gtamp_viewer)
  return()
endif()
find_program(GTAMP_CHROMIUM NAMES chromium chromium-browser)
if(NOT GTAMP_CHROMIUM)
  set(GTAMP_CHROMIUM chromium)  # the tests then fail and say so
endif()
set(script ${CMAKE_CURRENT_SOURCE_DIR}/view_test.js)
set(examples ${PROJECT_SOURCE_DIR}/examples)
function(viewer_test name)
  add_test(NAME viewer.${name}
           COMMAND ${GTAMP_NODE} ${script} --gtamp $<TARGET_FILE:gtamp> --chromium ${GTAMP_CHROMIUM}
                   --work ${CMAKE_CURRENT_BINARY_DIR}/${name} ${ARGN})
  set_tests_properties(viewer.${name} PROPERTIES TIMEOUT 300
                       ENVIRONMENT "NODE_PATH=${PROJECT_BINARY_DIR}/tools/viewer/node_modules")
endfunction()
viewer_test(roof_bolting --problem ${examples}/roof_bolting_1.json --plan-cmd manip --budget 60 --check-fk --check-fragments
            --expect "R1-&gt;R2 (H1, hole)" --expect "label robot")
viewer_test(packaging --problem ${examples}/packaging.json --plan-cmd manip --budget 60 --predicates --check-fk --check-fragments
            --expect "blocked by" --expect "step 1: " --expect "M1 R1-&gt;R2 (H1, goal1)")
viewer_test(navigation --problem ${examples}/navigation/scalability_6.yaml --plan-cmd nav --expect robot0005 --expect "Tokens")
viewer_test(planar_base --problem ${examples}/tiny.json --plan ${examples}/tiny_plan.json --check-fk --expect R1)
viewer_test(problem_only --problem ${examples}/tiny.json --expect "target")
add_test(NAME viewer.plan_clock COMMAND ${GTAMP_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/plan_test.mjs)
set_tests_properties(viewer.plan_clock PROPERTIES TIMEOUT 60)
viewer_test(meshes --problem ${CMAKE_CURRENT_SOURCE_DIR}/data/mesh_problem.json --offline --expect "data-meshes=\"2\"")
# The vendor ABB arm (STL meshes through package://) with the bolt gripper on tool0, offline.
viewer_test(real_roof_bolting --problem ${examples}/real/roof_bolting_1.json --plan-cmd manip --budget 60 --offline --check-fk
            --robot-meshes R1:7 --tool R1:tool0:gripper_base,finger_a,finger_b,tcp --check-tool R1:0,0,0.15 --expect "label robot")
# Objects whose shapes are mesh files (OBJ, PLY through package://, STL), scaled.
# and an arm whose root is not its base link, carrying a tool with a relative mesh.
viewer_test(mesh_objects --problem ${CMAKE_CURRENT_SOURCE_DIR}/data/mesh_objects.json --offline --robot-meshes R1:2
            --object-size rock:0.4,0.16,0.1 --object-size wedge:0.2,0.2,0.2 --object-size C1:0.04,0.04,0.06
            --robot-meshes R2:2 --tool R2:tool0:hand,tip --check-base R2 --expect "data-meshes=\"4\"")
viewer_test(navigation_map --problem ${examples}/navigation/sample.json --expect robot0001 --expect "no token held")
