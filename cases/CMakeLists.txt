# Each case is data read by the one executable. Its `ci` tier is an acceptance test (label
# "acceptance", run by CI); its `full` tier, the paper's resolution, is labelled "full" and runs
# only on purpose:  ctest -L full   (expected cost: README.md).
set(MPSFEM_ACCEPTANCE_CASES cantilever cantilever_3d still_water still_water_3d hydrostatic_plate antoci_gate)
# Tiers whose gates do not pass yet (README "Cases"): tests labelled "pending", run on purpose
# with  ctest -L pending  and kept out of CI until they pass.
set(MPSFEM_PENDING_CASES dam_break liao_2d)
set(MPSFEM_PENDING_TIERS ci.dam_break full.dam_break ci.liao_2d full.liao_2d)

foreach(case ${MPSFEM_ACCEPTANCE_CASES} ${MPSFEM_PENDING_CASES})
  foreach(tier ci full)
    add_test(NAME ${tier}.${case}
             COMMAND mpsfem validate ${CMAKE_CURRENT_SOURCE_DIR}/${case} --tier ${tier}
                     --out ${PROJECT_BINARY_DIR}/validation/${case}-${tier}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    if("${tier}.${case}" IN_LIST MPSFEM_PENDING_TIERS)
      set_tests_properties(${tier}.${case} PROPERTIES LABELS pending)
    elseif(tier STREQUAL "ci")
      set_tests_properties(${tier}.${case} PROPERTIES LABELS acceptance)
    else()
      set_tests_properties(${tier}.${case} PROPERTIES LABELS full)
    endif()
  endforeach()
endforeach()

# Stability of a hard case whose accuracy gates still fail (pending): its ci tier must run to its
# end (every [checks] invariant holding, the PPE converging, no NaN, no particle leaving the domain
# or entering a wall): `mpsfem run` exits non-zero on any of these. In CI, beside the acceptance
# runs. (antoci_gate's ci tier is an acceptance test: `validate` fails on the same errors.)
foreach(case dam_break)
  add_test(NAME stability.${case}
           COMMAND mpsfem run ${CMAKE_CURRENT_SOURCE_DIR}/${case} --tier ci --out ${PROJECT_BINARY_DIR}/stability/${case}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(stability.${case} PROPERTIES LABELS acceptance)
endforeach()

# liao_2d (pending: its ci tier fails the peak-time gates, README "Measured"): the
# coupled dam break through the first impact and the plate's first peak (0.31 s at ci), every
# invariant asserted after every step (no fluid inside the plate, none leaving the tank, PPE and
# Newton converged, no NaN). To 0.32 s, to keep CI short (~1.5 k steps, minutes on one core); the
# ci tier's own gates count halvings to 0.45 s (0.03 % since session 9's Newmark gamma = 0.55).
add_test(NAME stability.liao_2d
         COMMAND mpsfem run ${CMAKE_CURRENT_SOURCE_DIR}/liao_2d --tier ci --set "time.end=0.32 s"
                 --out ${PROJECT_BINARY_DIR}/stability/liao_2d
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(stability.liao_2d PROPERTIES LABELS acceptance)

# sloshing_baffle and the two verification cases of its rolling tank (issue #14), which live in
# its folder. The case's ci tier (both fillings, dp = 2 mm, to 1 s; every invariant asserted every
# step, the crutches gated) and free_sloshing are acceptance tests; slow_roll (its spurious-speed
# gate fails) is pending.
set(slosh ${CMAKE_CURRENT_SOURCE_DIR}/sloshing_baffle)
foreach(entry "sloshing_baffle=${slosh}" "free_sloshing=${slosh}/verification/free_sloshing"
              "slow_roll=${slosh}/verification/slow_roll")
  string(REPLACE "=" ";" pair "${entry}")
  list(GET pair 0 name)
  list(GET pair 1 dir)
  foreach(tier ci full)
    add_test(NAME ${tier}.${name}
             COMMAND mpsfem validate ${dir} --tier ${tier} --out ${PROJECT_BINARY_DIR}/validation/${name}-${tier}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    if(tier STREQUAL "full")
      set_tests_properties(${tier}.${name} PROPERTIES LABELS full)
    elseif(name STREQUAL "slow_roll")
      set_tests_properties(${tier}.${name} PROPERTIES LABELS pending)
    else()
      set_tests_properties(${tier}.${name} PROPERTIES LABELS acceptance)
    endif()
  endforeach()
endforeach()

# Bad input: exit code 2, a message naming file, key and problem, and no output directory.
function(mpsfem_input_error_test name regex)
  set(out ${PROJECT_BINARY_DIR}/input_errors/${name})
  add_test(NAME input_error.${name}
           COMMAND ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:mpsfem>;${ARGN};--out;${out}" -DEXIT=2
                   "-DREGEX=${regex}" -DNOT_EXISTS=${out} -P ${PROJECT_SOURCE_DIR}/cmake/expect_failure.cmake
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(input_error.${name} PROPERTIES LABELS unit)
endfunction()
set(cant ${CMAKE_CURRENT_SOURCE_DIR}/cantilever)
mpsfem_input_error_test(wrong_unit "case.toml \\(--set\\): key 'structure.plate.youngs_modulus': wrong unit"
                        run ${cant} --set "structure.plate.youngs_modulus=10 m")
mpsfem_input_error_test(unphysical_poisson "structure.plate.poisson_ratio': unphysical value 0.5"
                        run ${cant} --set structure.plate.poisson_ratio=0.5)
mpsfem_input_error_test(negative_modulus "structure.plate.youngs_modulus': unphysical value -1"
                        run ${cant} --set structure.plate.youngs_modulus=-1.0)
mpsfem_input_error_test(unknown_key "key 'structure.plate.youngs_modulos': unknown key"
                        run ${cant} --set structure.plate.youngs_modulos=1.0)
mpsfem_input_error_test(wrong_type "key 'structure.plate.element_order': wrong type"
                        run ${cant} --set structure.plate.element_order=two)
mpsfem_input_error_test(mesh_larger_than_body "element_size': element size 0.05 m is larger than the body"
                        run ${cant} --set "structure.plate.element_size=5 cm")
mpsfem_input_error_test(zero_time_step "key 'time.dt': unphysical value 0"
                        run ${cant} --set time.dt=0.0)
mpsfem_input_error_test(check_unknown_structure "key 'checks.no_fluid_in_gate.structure': no structure named 'nope'"
                        run ${CMAKE_CURRENT_SOURCE_DIR}/antoci_gate --set checks.no_fluid_in_gate.structure=\"nope\")
mpsfem_input_error_test(wall_function_without_viscosity "key 'fluid.wall_function': needs kinematic_viscosity > 0"
                        run ${CMAKE_CURRENT_SOURCE_DIR}/dam_break --set fluid.wall_function=true --set "fluid.kinematic_viscosity=0 m^2/s")
mpsfem_input_error_test(missing_case "case file not found" run ${CMAKE_CURRENT_SOURCE_DIR}/no_such_case)
mpsfem_input_error_test(covered_faces_on_a_moving_box "key 'walls.gate.ghost_where_covered': is decided once, at the start, and a moving box uncovers its faces"
                        run ${CMAKE_CURRENT_SOURCE_DIR}/liao_2d --set walls.gate.ghost_where_covered=true)
# `mpsfem run` without --tier runs the case's base. Until session 21 it shared its variable with
# validate's --tier, whose default is ci: `mpsfem run cases/antoci_gate` ran the ci tier (dp = 1.5 mm),
# and this case file, which has no [tiers], stopped with "this case defines no tiers".
add_test(NAME run.without_tier
         COMMAND sh -c "rm -rf \"$1\" && \"$0\" run cases/hydrostatic_plate/verification/plate_3d/diagnostics/rigid_floor.toml --set 'time.end=\"2 ms\"' --out \"$1\""
                 $<TARGET_FILE:mpsfem> ${PROJECT_BINARY_DIR}/run_without_tier
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(run.without_tier PROPERTIES LABELS unit)
set(cant3d ${CMAKE_CURRENT_SOURCE_DIR}/cantilever_3d)
mpsfem_input_error_test(symmetry_unknown_group "key 'structure.plate.symmetry.y': no physical group named 'nope'"
                        run ${cant3d} --set structure.plate.symmetry.y=[\"nope\"])
mpsfem_input_error_test(symmetry_unknown_component "key 'structure.plate.symmetry.w': a symmetry plane is named by the component it holds: one of x, y, z"
                        run ${cant3d} --set structure.plate.symmetry.w=[\"sides\"])
mpsfem_input_error_test(symmetry_not_a_plane "key 'structure.plate.symmetry.x': a facet of 'sides' is not normal to x"
                        run ${cant3d} --set structure.plate.symmetry.x=[\"sides\"])
mpsfem_input_error_test(metric_unknown_probe "key 'validation.metrics.rmse_tip_deflection.probe': no probe named 'nope'"
                        validate ${cant} --check --set validation.metrics.rmse_tip_deflection.probe=\"nope\")
mpsfem_input_error_test(frame_unknown_kind "key 'frame.kind': .*sine" run ${slosh} --set frame.kind=\"spin\")
mpsfem_input_error_test(frame_table_missing "key 'frame.file'" run ${slosh}
                        --set frame.kind=\"table\" --set frame.file=\"sloshing_baffle/no_such_roll.csv\")

# Ctrl-C and kill -9 mid-run: the results file stays readable up to the last flush.
foreach(sig INT KILL)
  add_test(NAME interrupt.${sig}
           COMMAND ${PROJECT_SOURCE_DIR}/tests/interrupt_test.sh $<TARGET_FILE:mpsfem> ${MPSFEM_PYTHON}
                   ${CMAKE_CURRENT_SOURCE_DIR}/cantilever ${PROJECT_BINARY_DIR}/interrupt_${sig} ${sig}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(interrupt.${sig} PROPERTIES LABELS unit TIMEOUT 120)
endforeach()

# Output safety (issue #17): an output folder that cannot be created or written, or a disk without
# room for what the run will write (its snapshots, probes and checkpoints, estimated from the
# scene's size), stops the run with exit 2 before anything is written.
add_test(NAME input_error.output_not_writable
         COMMAND ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:mpsfem>;run;${CMAKE_CURRENT_SOURCE_DIR}/cantilever;--tier;ci;--out;/proc/mpsfem_output_test"
                 -DEXIT=2 "-DREGEX=/proc/mpsfem_output_test: cannot create or write the output directory" -P ${PROJECT_SOURCE_DIR}/cmake/expect_failure.cmake
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set(full_disk_out ${PROJECT_BINARY_DIR}/input_errors/output_disk_too_small)
add_test(NAME input_error.output_disk_too_small
         COMMAND ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:mpsfem>;run;${CMAKE_CURRENT_SOURCE_DIR}/dam_break;--tier;ci;--set;time.output_interval=1e-9;--out;${full_disk_out}"
                 -DEXIT=2 "-DREGEX=the run needs about [0-9.e+]+ GB .results and checkpoints., the disk has" -DNOT_EXISTS=${full_disk_out}
                 -P ${PROJECT_SOURCE_DIR}/cmake/expect_failure.cmake
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(input_error.output_not_writable input_error.output_disk_too_small PROPERTIES LABELS unit)

# Checkpoint and restart (issue #17): a run stopped at N steps, interrupted (SIGTERM) or killed
# (SIGKILL) after an interval checkpoint, and continued with --restart, writes the same probes.csv
# and results.h5 as the run of 2N steps, bit for bit; then the refusals (other parameters, case,
# code revision; no checkpoint; a fresh run over one). Dam break: the fluid alone; antoci_gate's
# ci set-up: the coupled scheme (IQN-ILS with reused columns, FE Newton with a reused tangent).
add_test(NAME restart.dam_break
         COMMAND ${PROJECT_SOURCE_DIR}/tests/restart_test.sh $<TARGET_FILE:mpsfem> ${MPSFEM_PYTHON}
                 ${CMAKE_CURRENT_SOURCE_DIR}/dam_break ${PROJECT_BINARY_DIR}/restart_dam_break 150 --refusals
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME restart.antoci_gate
         COMMAND ${PROJECT_SOURCE_DIR}/tests/restart_test.sh $<TARGET_FILE:mpsfem> ${MPSFEM_PYTHON}
                 ${CMAKE_CURRENT_SOURCE_DIR}/antoci_gate ${PROJECT_BINARY_DIR}/restart_antoci_gate 30
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(restart.dam_break restart.antoci_gate PROPERTIES LABELS acceptance TIMEOUT 300)

# The one command for the paper (issue #16), end to end on the cantilever's ci tier.
add_test(NAME reproduce.cantilever_ci
         COMMAND ${PROJECT_SOURCE_DIR}/tests/reproduce_test.sh ${MPSFEM_PYTHON} $<TARGET_FILE:mpsfem>
                 ${PROJECT_BINARY_DIR}/reproduce_cantilever_ci
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(reproduce.cantilever_ci PROPERTIES LABELS acceptance TIMEOUT 600)
# Its cost model's step count (fixed steps; adaptive ones scaled as end / dp from the measured runs).
add_test(NAME reproduce.cost_model COMMAND ${MPSFEM_PYTHON} ${PROJECT_SOURCE_DIR}/tests/reproduce_model_test.py)
set_tests_properties(reproduce.cost_model PROPERTIES LABELS unit TIMEOUT 60)

# Fuzzed inputs (issue #17): 1 000 malformed inputs derived from the shipped cases (tests/fuzz):
# each must end in exit 2 naming its file, or in a run that starts correctly; never a crash, a
# hang or an internal error.
add_test(NAME fuzz.inputs
         COMMAND ${MPSFEM_PYTHON} ${PROJECT_SOURCE_DIR}/tests/fuzz/fuzz_inputs.py --mpsfem $<TARGET_FILE:mpsfem>
                 --source ${PROJECT_SOURCE_DIR} --count 1000 --jobs 1
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(fuzz.inputs PROPERTIES LABELS acceptance TIMEOUT 1500)

# The 3D coupling verification of issue #15 (hydrostatic_plate/verification/plate_3d): the 3D plate
# held in y against the same set-up in 2D, run beside (~100 s on one thread). Pending until session
# 21, when its 5 % load deficit was found in the box walls' typing (README "The fix").
add_test(NAME ci.hydrostatic_plate_3d
         COMMAND mpsfem validate ${CMAKE_CURRENT_SOURCE_DIR}/hydrostatic_plate/verification/plate_3d --tier ci
                 --out ${PROJECT_BINARY_DIR}/validation/hydrostatic_plate_3d-ci
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(ci.hydrostatic_plate_3d PROPERTIES LABELS acceptance)

# Two points of hydrostatic_plate's measured stability envelope (issue #19; its README "Stability
# envelope"), ci resolution, to 0.1 s: the default scheme (IQN-ILS) at the case's plate is stable;
# the staggered scheme at rho_s = 8100 kg/m^3, the heaviest plate it was measured unstable at (10800:
# stable), is stopped by the added-mass alarm with its diagnostic and writes nothing after it; with
# the alarm off it runs on and the energy criterion (energy_created) classes it unstable.
add_test(NAME stability_envelope.hydrostatic_plate
         COMMAND ${PROJECT_SOURCE_DIR}/tests/envelope_test.sh $<TARGET_FILE:mpsfem> ${MPSFEM_PYTHON}
                 ${CMAKE_CURRENT_SOURCE_DIR}/hydrostatic_plate ${PROJECT_BINARY_DIR}/stability_envelope_hydrostatic_plate
                 "8100 kg/m^3" "0.1 s"
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(stability_envelope.hydrostatic_plate PROPERTIES LABELS acceptance TIMEOUT 900)

# The staggered scheme on liao_2d's measured envelope (its README "Stability envelope"), ci tier to
# 0.45 s: with the case's plate (1161.54 kg/m^3) it runs through the water's first impact and is
# stopped by the added-mass alarm at 0.359 s (0.401 s with the collision model, session 24), once the plate is wetted over its height (without the
# alarm its interface account keeps growing); with a plate of 17 700 kg/m^3 (rho_s/rho_f = 17.7, the
# added-mass estimate's G = 1) it runs to its end with no alarm and the energy criterion passing,
# through the impact that raised the force's signature alone at every density (session 16). Its
# accuracy gates do not enter ("stable" or "wrong"). ~6 min on one thread.
add_test(NAME stability_envelope.liao_2d
         COMMAND ${PROJECT_SOURCE_DIR}/tests/envelope_css_test.sh $<TARGET_FILE:mpsfem> ${MPSFEM_PYTHON}
                 ${CMAKE_CURRENT_SOURCE_DIR}/liao_2d ${PROJECT_BINARY_DIR}/stability_envelope_liao_2d
                 plate plate "1161.54 kg/m^3" "17700 kg/m^3" "stable,wrong"
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(stability_envelope.liao_2d PROPERTIES LABELS acceptance TIMEOUT 1200)

# The staggered scheme's measured boundary on sloshing_baffle (its README "Stability envelope"), ci
# tier, case 1: CSS with a baffle of 4400 kg/m^3 (rho_s/rho_f 4.8) is stopped by the added-mass
# alarm, with 8800 (9.6) it runs to 1 s and is stable. The default (IQN-ILS) point is
# ci.sloshing_baffle, whose gates include the energy criterion. ~70 s on one thread.
add_test(NAME stability_envelope.sloshing_baffle
         COMMAND ${PROJECT_SOURCE_DIR}/tests/envelope_css_test.sh $<TARGET_FILE:mpsfem> ${MPSFEM_PYTHON}
                 ${CMAKE_CURRENT_SOURCE_DIR}/sloshing_baffle ${PROJECT_BINARY_DIR}/stability_envelope_sloshing_baffle
                 baffle baffle "4400 kg/m^3" "8800 kg/m^3"
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(stability_envelope.sloshing_baffle PROPERTIES LABELS acceptance TIMEOUT 900)

# The staggered scheme on antoci_gate's measured envelope (its README "Stability envelope"), ci
# tier: CSS holds at no gate density up to 40x, so only the outside point runs: at the case's gate
# (1100 kg/m^3) it is stopped by the added-mass alarm (0.105 s) with finite probes; with the alarm
# off the run is still classed unstable, by its energy account (0.19), and this test fails. The
# default (IQN-ILS) point is ci.antoci_gate, whose gates include the energy criterion. ~15 s.
add_test(NAME stability_envelope.antoci_gate
         COMMAND ${PROJECT_SOURCE_DIR}/tests/envelope_css_test.sh $<TARGET_FILE:mpsfem> ${MPSFEM_PYTHON}
                 ${CMAKE_CURRENT_SOURCE_DIR}/antoci_gate ${PROJECT_BINARY_DIR}/stability_envelope_antoci_gate
                 gate gate "1100 kg/m^3" none
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(stability_envelope.antoci_gate PROPERTIES LABELS acceptance TIMEOUT 300)

# Scheduling: ctest -j2 starts the tests of highest COST first. A fresh clone has no timings of its
# own (Testing/Temporary/CTestCostData.txt), so the longest acceptance tests carry the seconds they
# took in session 17's fresh-clone CI (two at a time): started last, stability_envelope.liao_2d
# alone set the end of that run (ctest 1 517 s against ~1 360 s of work per core).
set_tests_properties(ci.sloshing_baffle PROPERTIES COST 660)
set_tests_properties(fuzz.inputs PROPERTIES COST 420)
set_tests_properties(stability_envelope.liao_2d PROPERTIES COST 400)
set_tests_properties(ci.antoci_gate PROPERTIES COST 300)
set_tests_properties(stability.liao_2d PROPERTIES COST 230)
set_tests_properties(ci.free_sloshing PROPERTIES COST 160)
