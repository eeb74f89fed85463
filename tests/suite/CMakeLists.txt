# tests/suite: the shortened rough-terrain suite of issue 8 (wbc-suite, trot and crawl, seeds 1-2,
# both robots) with asserted pass counts, so a regression shows. The full suite and its
# table: README "Rough terrain"; the measurements behind every rough-terrain parameter: README.md
# in this folder. Runs 32 wbc-sim runs (26 trot, 6 crawl at 0.15 m/s) on 2 jobs
# (about 40 s on the shared dev machine), plus 32 (16 per robot) with the published descriptions.
# Counts are the measured ones (README table, seeds 1-2); scenarios that miss the issue's
# targets are left out here (they would only assert a failure). HyQ +-6 cm and cobbles trot
# run over 60 and 10 seeds in suite_rough_terrain_hyq(_6cm) below: at 2 seeds a 60 % cell
# asserts a coin flip that any change of the controller reshuffles.
# One suite test: wbc-suite writing into ${CMAKE_CURRENT_BINARY_DIR}/OUT, the rest of the
# arguments its own (--robots, --only, the --require assertions), labelled suite and
# closed_loop, TIMEOUT [s].
function(wbc_suite_test name out timeout)
  add_test(NAME ${name}
           COMMAND $<TARGET_FILE:wbc-suite> --out ${CMAKE_CURRENT_BINARY_DIR}/${out} ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS "suite;closed_loop" TIMEOUT ${timeout})
endfunction()

if(TARGET wbc-suite AND TARGET wbc-sim)
  set(_req
    --require flat/hyq/trot>=1 --require flat/anymal/trot>=1
    --require rough_3cm/hyq/trot>=2 --require rough_3cm/anymal/trot>=2
    --require step_up_5cm/hyq/trot>=1 --require step_up_5cm/anymal/trot>=1
    --require step_down_5cm/hyq/trot>=1 --require step_down_5cm/anymal/trot>=1
    --require slope_up_10deg/hyq/trot>=1 --require slope_down_10deg/hyq/trot>=1
    --require slope_up_10deg/anymal/trot>=1 --require slope_down_10deg/anymal/trot>=1
    --require push_0.2bw/hyq/trot>=1 --require push_0.2bw/anymal/trot>=1
    # no target in the issue (0.1 and 0.3 BW, mu = 0.5), but passing since they were added
    --require push_0.1bw/hyq/trot>=1 --require push_0.1bw/anymal/trot>=1
    --require push_0.3bw/hyq/trot>=1 --require push_0.3bw/anymal/trot>=1
    --require low_friction_mu0.5/hyq/trot>=1 --require low_friction_mu0.5/anymal/trot>=1
    --require sensor_noise_bias/hyq/trot>=2 --require sensor_noise_bias/anymal/trot>=2
    --require flat/hyq/crawl>=1 --require flat/anymal/crawl>=1
    --require step_up_5cm/hyq/crawl>=1 --require step_up_5cm/anymal/crawl>=1
    --require step_down_5cm/hyq/crawl>=1 --require step_down_5cm/anymal/crawl>=1)
  # The published descriptions (WBC_PUBLISHED_MODELS: wbc-suite adds them to its default
  # robots on every scenario; here the --only list below; README "Rough terrain"). Asserted
  # at the measured seed 1-2 counts, every cell of the list (all pass). pub_anymal_b's +-3 cm
  # trot: 10/10 with the rough-terrain trot timing (5/10 before, seeds 1-2 short of 3 m), 9/10
  # in session 18 before its file was re-synced to robots/anymal's (30/30 over seeds 1-30
  # after). pub_hyq's crawl on the 5 cm steps: a joint_limit fault and a run short until
  # session 18, 1/1 each with HyQ's crawl_velocity_gain; its 10 deg climb ran short (2.85 m)
  # until its file was re-synced to robots/hyq's in session 19 (the crawl's lateral sway off).
  if(WBC_PUBLISHED_MODELS)
    list(APPEND _req
      --require flat/pub_hyq/crawl>=1 --require step_up_5cm/pub_hyq/crawl>=1
      --require step_down_5cm/pub_hyq/crawl>=1
      --require flat/pub_hyq/trot>=1 --require flat/pub_anymal_b/trot>=1
      --require flat/pub_anymal_b/crawl>=1 --require step_up_5cm/pub_anymal_b/crawl>=1
      --require rough_3cm/pub_hyq/trot>=2 --require rough_3cm/pub_anymal_b/trot>=2
      --require step_down_5cm/pub_anymal_b/crawl>=1
      --require step_up_5cm/pub_hyq/trot>=1 --require step_up_5cm/pub_anymal_b/trot>=1
      --require step_down_5cm/pub_hyq/trot>=1 --require step_down_5cm/pub_anymal_b/trot>=1
      --require push_0.2bw/pub_hyq/trot>=1 --require push_0.2bw/pub_anymal_b/trot>=1
      --require slope_up_10deg/pub_hyq/trot>=1 --require slope_up_10deg/pub_anymal_b/trot>=1
      --require slope_down_10deg/pub_hyq/trot>=1 --require slope_down_10deg/pub_anymal_b/trot>=1
      --require sensor_noise_bias/pub_hyq/trot>=2 --require sensor_noise_bias/pub_anymal_b/trot>=2
      --require push_0.1bw/pub_hyq/trot>=1 --require push_0.1bw/pub_anymal_b/trot>=1
      --require push_0.3bw/pub_hyq/trot>=1 --require push_0.3bw/pub_anymal_b/trot>=1
      --require low_friction_mu0.5/pub_hyq/trot>=1 --require low_friction_mu0.5/pub_anymal_b/trot>=1)
  endif()
  wbc_suite_test(suite_rough_terrain_short suite_short 600
                 --seeds 2 --jobs 2 --gaits trot,crawl
                 --only flat,rough_3cm,step_up_5cm,step_down_5cm,slope_up_10deg,slope_down_10deg,push,low_friction,sensor_noise
                 ${_req})

  # HyQ's rough trot cells. Cobbles over the suite's 10 seeds at 9 (measured 10/10 with the
  # rough-ground trot apex rough_step_height 0.12, also at 0.13 and 0.15, and after every
  # solver change since; 91 -> 95/100 with the rough duty 0.6). +-6 cm (target 90 %, missed on the suite's seeds 1-10,
  # met over seeds: README "Rough terrain") over 60 seeds: its outcomes reshuffle per seed with any change (seeds
  # 1-10 read 7/10, then 4/10 after a change that only moved rounding), so 10 seeds assert a
  # coin flip. With the rough duty 0.6 (session 9) 37/60 and 61/100, against 26/60 and
  # 39/100 at duty 0.5. Asserted at 28 of 60: P(<= 27) ~ 1.3 % at a rate of 0.6, while the
  # duty-0.5 rate of 0.4 would pass it only ~17 % of the time. Session 11, with eq. 18's
  # inertial term (tests/suite/README.md "Eq. 18 with its inertial term"): 37 -> 44/60, 329 -> 393 of 600 on
  # seeds 101-700; asserted at 32: P(<= 31) ~ 1.3 % at a rate of 0.66. Session 12, with
  # HyQ's torque rows (tests/suite/README.md "HyQ's torque rows"): 44 -> 49/60, 136 -> 160/200 on seeds
  # 101-300; asserted at 40: P(<= 39) ~ 0.3 % at a rate of 0.8. Session 14, with HyQ's
  # trailing-leg governor (tests/suite/README.md "The trailing-leg governor"): 44 -> 55/60, 567 -> 622 of
  # 660 seeds; asserted at 50: P(<= 49) ~ 0.1 % at a rate of 0.94, while the rate of 0.86
  # before it would pass ~79 % of the time (a ~8 % regression shows only in a sweep over seeds).
  wbc_suite_test(suite_rough_terrain_hyq suite_hyq 600
                 --seeds 10 --jobs 2 --robots hyq --gaits trot --only cobbles_8cm
                 --require cobbles_8cm/hyq/trot>=9)
  wbc_suite_test(suite_rough_terrain_hyq_6cm suite_hyq_6cm 900
                 --seeds 60 --jobs 2 --robots hyq --gaits trot --only rough_6cm
                 --require rough_6cm/hyq/trot>=50)

  # HyQ's 20 deg slopes (tests/suite/README.md "Slope posture"): up 0/1 before the slope posture (short,
  # 2.51 m: the front HFE at its limit), 1/1 with it; down 1/1 before and after. Also
  # measured with the suite's sensor noise on seeds 1-10: up 0 -> 9/10, down 8 -> 9/10.
  wbc_suite_test(suite_slopes_hyq suite_slopes_hyq 600
                 --jobs 2 --robots hyq --gaits trot --only slope_up_20deg,slope_down_20deg
                 --require slope_up_20deg/hyq/trot>=1 --require slope_down_20deg/hyq/trot>=1)

  # ANYmal's slopes (tests/suite/README.md "ANYmal's slope lean and bounded height rise"): 20 deg up 0/1
  # before both (a fall at 0.08 m), 1/1 with them (3.69 m; 8/10 with the suite's sensor
  # noise; 10/10 since session 16); the 10 deg cells 1/1 before and after (10 deg up 3.02 ->
  # 3.25 m). 20 deg down passes its cell since session 16 (tests/suite/README.md "ANYmal's foothold gains": 3.27
  # m; 6/10 with the suite's sensor noise then, 9/10 since ANYmal's swing lead, session 17):
  # asserted since session 19 (the cell itself has no noise: one deterministic run).
  wbc_suite_test(suite_slopes_anymal suite_slopes_anymal 600
                 --jobs 2 --robots anymal --gaits trot
                 --only slope_up_10deg,slope_down_10deg,slope_up_20deg,slope_down_20deg
                 --require slope_up_10deg/anymal/trot>=1 --require slope_down_10deg/anymal/trot>=1
                 --require slope_up_20deg/anymal/trot>=1 --require slope_down_20deg/anymal/trot>=1)

  # HyQ's crawl on rough ground (10 seeds of cobbles, the 10 cm steps; tests/suite/README.md "Rough-ground
  # crawl apex"): measured cobbles 9/10 (6/10 before the crawl apex and crawl_velocity_gain
  # 0.05), asserted at 8 for the reshuffling of a 90 % cell (20 seeds: 18/20); 10 cm up and
  # down 1/1 (0/1 before).
  wbc_suite_test(suite_rough_terrain_hyq_crawl suite_hyq_crawl 600
                 --seeds 10 --jobs 2 --robots hyq --gaits crawl
                 --only cobbles_8cm,step_up_10cm,step_down_10cm
                 --require cobbles_8cm/hyq/crawl>=8 --require step_up_10cm/hyq/crawl>=1
                 --require step_down_10cm/hyq/crawl>=1)

  # HyQ's 10 cm step up with the riser at 24 positions (x0 = 0.775 + 0.025 seed m; tests/suite/README.md
  # "Shank collisions", "HyQ's crawl over a riser", "The riser re-plan's retry"): since
  # session 20 the shanks collide, and a hind shank on the riser's edge stops its foot 7-11 cm
  # short of the face (trot 24/24 -> 2/24, crawl 23/24 -> 14/24); with the riser re-plan trot
  # 21/24, crawl 17/24; session 21, with the crawl speed loop and apex 0.14 m, crawl 24/24
  # (96/96 over 96 positions 6.25 mm apart), with the re-plan's retry trot 24/24 (93/96);
  # session 22, with the trot speed loop, trot 23/24 (94/96; "HyQ's trot speed loop").
  # Asserted at trot 22 (P(<= 21) ~ 4 % at a rate of 0.97; without the retry 21/24 here, but
  # at its rate of 0.906 over positions another 24 would pass 22 ~ 61 % of the time, so this
  # floor guards the retry weakly) and crawl 22 (P(<= 21) < 1 % at 0.99; without the speed
  # loop and apex 17/24 here, and at their 0.74 over positions 22 passes ~3 % of the time).
  wbc_suite_test(suite_steps_x_hyq suite_steps_x_hyq 600
                 --seeds 24 --jobs 2 --robots hyq --gaits trot,crawl --only step_x_up_10cm
                 --require step_x_up_10cm/hyq/crawl>=22 --require step_x_up_10cm/hyq/trot>=22)

  # The other 10 cm (ANYmal 8 cm) cells with the riser at a position per seed: ANYmal up, and
  # down for both robots and gaits, 10/10 each on the suite's seeds (session 18's table and
  # 19's); asserted at 8 of 10 (P(<= 7) ~ 1 % at a rate of 0.95). Session 23, with ANYmal's
  # touch-down threshold 40 N: ANYmal up, trot, 9/10 (91/96 over 96 positions, 96 before).
  wbc_suite_test(suite_steps_x_anymal suite_steps_x_anymal 600
                 --seeds 10 --jobs 2 --robots anymal --gaits trot,crawl --only step_x_
                 --require step_x_up_10cm/anymal/trot>=8 --require step_x_up_10cm/anymal/crawl>=8
                 --require step_x_down_10cm/anymal/trot>=8
                 --require step_x_down_10cm/anymal/crawl>=8)
  wbc_suite_test(suite_steps_x_down_hyq suite_steps_x_down_hyq 600
                 --seeds 10 --jobs 2 --robots hyq --gaits trot,crawl --only step_x_down
                 --require step_x_down_10cm/hyq/trot>=8 --require step_x_down_10cm/hyq/crawl>=8)

  # ANYmal's +-3 cm trot over the suite's 10 seeds, at the issue's 100 % target (measured
  # 10/10 with the rough-terrain trot timing on; 9/10 before it), and its cobbles trot
  # (tests/suite/README.md "ANYmal trot: the next support line", "ANYmal's rough trot apex"): measured 7/10
  # with the four-feet sway (4/10 without), 8/10 with the touch-down hold and with the rough
  # apex 0.10 (179/200 on seeds 101-300), asserted at 6 (P(<= 5) ~ 0.2 % at 0.9). Session
  # 16, with ANYmal's foothold gains: 9/10, 99/100 on seeds 101-200; asserted at 7 (P(<= 6)
  # ~ 0.1 % at 0.95).
  wbc_suite_test(suite_rough_terrain_anymal suite_anymal 600
                 --seeds 10 --jobs 2 --robots anymal --gaits trot --only rough_3cm,cobbles_8cm
                 --require rough_3cm/anymal/trot>=10 --require cobbles_8cm/anymal/trot>=7)

  # ANYmal's +-6 cm trot (target 90 %, met since session 17) over 60 seeds: 15/60 before the rough
  # trot apex 0.10 (session 10, tests/suite/README.md "ANYmal's rough trot apex"), 26/60 with it (and 38 ->
  # 87 of 200 on seeds 101-300). Asserted at 17: P(<= 16) ~ 0.6 % at a rate of 0.435.
  # Session 14, with the trailing-leg governor (tests/suite/README.md "The trailing-leg governor"): 26 ->
  # 28/60, 113 -> 138 of 260 seeds; asserted at 21: P(<= 20) ~ 0.2 % at a rate of 0.53.
  # Session 15, with the bounded height rise and the slope lean (tests/suite/README.md "ANYmal's slope lean
  # and bounded height rise"): 28 -> 41/60, 138 -> 171 of 260 seeds; asserted at 30:
  # P(<= 29) ~ 0.4 % at a rate of 0.658.
  # Session 16, with ANYmal's foothold gains (tests/suite/README.md "ANYmal's foothold gains"): 41 -> 54/60,
  # 171 -> 223 of 260 seeds; asserted at 44: P(<= 43) ~ 0.6 % at a rate of 0.85.
  # Session 17, with ANYmal's swing lead (tests/suite/README.md "ANYmal's swing lead"): 54 -> 56/60, 394 ->
  # 442 of 480 seeds; asserted at 48: P(<= 47) ~ 0.1 % at a rate of 0.92.
  # Session 23, with ANYmal's touch-down threshold 40 N (tests/suite/README.md "ANYmal's touch-down
  # threshold"): 56 -> 59/60, 551 -> 569 of 600 seeds; asserted at 51: P(<= 50) ~ 0.1 % at a
  # rate of 0.948, while the rate of 0.918 before it would pass ~98 % of the time.
  wbc_suite_test(suite_rough_terrain_anymal_6cm suite_anymal_6cm 900
                 --seeds 60 --jobs 2 --robots anymal --gaits trot --only rough_6cm
                 --require rough_6cm/anymal/trot>=51)

  # ANYmal's crawl on cobbles over the suite's 10 seeds (tests/suite/README.md "ANYmal's rough-ground crawl
  # apex"): measured 10/10 with rough_crawl_step_height 0.08 and crawl_velocity_gain 0 (0/10
  # before: "short" x9, the 6 cm apex stubbing box sides), 9/10 with the step-up adaptation
  # (session 6), asserted at 8 for the reshuffling of a 90 % cell; 10 cm down 1/1 as before.
  wbc_suite_test(suite_rough_terrain_anymal_crawl suite_anymal_crawl 600
                 --seeds 10 --jobs 2 --robots anymal --gaits crawl
                 --only cobbles_8cm,step_down_10cm
                 --require cobbles_8cm/anymal/crawl>=8 --require step_down_10cm/anymal/crawl>=1)

  # The 10 cm steps (8 cm for ANYmal) up and down, both robots and gaits (tests/suite/README.md "Step-up
  # adaptation"): up 0/1 before the step-up adaptation for HyQ trot ("short" 2.92 m), ANYmal
  # trot (a fall at 1.11 m) and ANYmal crawl ("short" 2.87 m), 1/1 with it; HyQ crawl up and
  # every step down 1/1 before and after. HyQ's trot up went 1/1 -> 0/1 ("short" 2.67 m)
  # when the shanks began to collide, and back to 1/1 (3.17 m) with the riser re-plan
  # (session 20, tests/suite/README.md "Shank collisions").
  wbc_suite_test(suite_steps_10cm suite_steps_10cm 600
                 --jobs 2 --robots hyq,anymal --gaits trot,crawl
                 --only step_up_10cm,step_down_10cm
                 --require step_up_10cm/hyq/trot>=1 --require step_up_10cm/hyq/crawl>=1
                 --require step_up_10cm/anymal/trot>=1 --require step_up_10cm/anymal/crawl>=1
                 --require step_down_10cm/hyq/trot>=1 --require step_down_10cm/anymal/trot>=1
                 --require step_down_10cm/anymal/crawl>=1)

  # The published ANYmal B with the straight-knee guard (session 26, tests/suite/README.md "The
  # straight-knee guard"): its URDF lets the knees through the straight leg, and before the
  # guard its crawl down the 8 cm step read 0/1 and 3/10 at the riser positions (a touch-down
  # read in the air on a straight front leg, the QP taking the load off the real support)
  # and its 20 deg descent a tilt fault at 0.86 m; with it 1/1, 10/10 and 1/1 (margins 0.3-0.45
  # rad pass all three). Asserted at 8 of 10 at the riser positions (P(<= 7) ~ 1 % at a rate
  # of 0.95), while the 0.3 before the guard would pass it ~0.2 % of the time; the trot cells
  # (10 cm down 1/1, 9/10 at the riser positions before and after) at the same floors.
  if(WBC_PUBLISHED_MODELS)
    wbc_suite_test(suite_knee_guard_pub_anymal_b suite_knee_guard 600
                   --seeds 10 --jobs 2 --robots pub_anymal_b --gaits trot,crawl
                   --only step_down_10cm,step_x_down_10cm,slope_down_20deg
                   --require step_down_10cm/pub_anymal_b/crawl>=1
                   --require step_x_down_10cm/pub_anymal_b/crawl>=8
                   --require step_down_10cm/pub_anymal_b/trot>=1
                   --require step_x_down_10cm/pub_anymal_b/trot>=8
                   --require slope_down_20deg/pub_anymal_b/trot>=1)
  endif()

  # Bad input of wbc-suite: a clear error, exit 2, nothing run.
  add_test(NAME suite_bad_input
           COMMAND sh -c "out=$($<TARGET_FILE:wbc-suite> --robots cheetah 2>&1); test $? -eq 2 && echo \"$out\" | grep -q \"unknown robot 'cheetah'\"")
  set_tests_properties(suite_bad_input PROPERTIES LABELS suite)
  # --urdf / --params name a robot that is run and a file that exists; --urdf reaches every
  # wbc-sim command line of that robot (and only of it).
  set(urdf_ ${PROJECT_SOURCE_DIR}/robots/hyq/hyq.urdf)
  add_test(NAME suite_bad_input_files
           COMMAND sh -c "out=$($<TARGET_FILE:wbc-suite> --robots hyq --urdf anymal=${urdf_} 2>&1); test $? -eq 2 && echo \"$out\" | grep -q \"robot 'anymal', which is not run\" && out=$($<TARGET_FILE:wbc-suite> --robots hyq --urdf hyq=/nonexistent.urdf 2>&1); test $? -eq 2 && echo \"$out\" | grep -q \"urdf: no file '/nonexistent.urdf'\" && out=$($<TARGET_FILE:wbc-suite> --params hqy=${urdf_} 2>&1); test $? -eq 2 && echo \"$out\" | grep -q \"unknown robot 'hqy'\"")
  add_test(NAME suite_urdf_passed_to_wbc_sim
           COMMAND sh -c "out=$($<TARGET_FILE:wbc-suite> --robots hyq,anymal --only flat --urdf hyq=${urdf_} --list) && test $(echo \"$out\" | grep -c -- '--robot hyq .*--urdf ${urdf_}') -eq 2 && test $(echo \"$out\" | grep -c -- '--urdf') -eq 2")
  # --first-seed: the random scenarios run seeds K..K+N-1 (terrain and --seed), the others
  # once; a first seed of 0 is refused by name.
  add_test(NAME suite_first_seed
           COMMAND sh -c "out=$($<TARGET_FILE:wbc-suite> --robots hyq --gaits trot --only rough_6cm,flat --seeds 3 --first-seed 598 --list) && test $(echo \"$out\" | grep -c -- '--robot hyq') -eq 4 && for k in 598 599 600; do echo \"$out\" | grep -q -- \"heightfield:0.12,0.1,$k --seed $k \" || exit 1; done && ! echo \"$out\" | grep -q -- 'heightfield:0.12,0.1,601' && out=$($<TARGET_FILE:wbc-suite> --first-seed 0 2>&1); test $? -eq 2 && echo \"$out\" | grep -q \"first-seed needs 1..1000000, got '0'\"")
  set_tests_properties(suite_bad_input_files suite_urdf_passed_to_wbc_sim suite_first_seed
                       PROPERTIES LABELS suite)
endif()
