# The CommonRoad verification report of docs/batch.md: every bundled scenario, verified at
# k = 0..9 with the prediction horizon of Section 6.5 by both algorithms (Alg. 6.1 and 6.2).
# The ego plans along the lanelet centre lines; where the goal has no position (no route for the
# planner) it drives straight on at its initial speed (plans/, scripts/make_straight_plans.py).
#   safeset batch examples/batch/commonroad.yaml --out out/commonroad
x-options: &traffic {steps: 10, horizon: 17, algorithm: both}
jobs:
  - command: traffic
    scenario: ../../data/commonroad/2018b/DEU_A9-2_1_T-1.xml
    options: *traffic
  - command: traffic
    scenario: ../../data/commonroad/2018b/DEU_Ffb-1_3_T-1.xml
    options: *traffic
  - command: traffic
    scenario: ../../data/commonroad/2018b/DEU_Muc-3_1_T-1.xml
    options: *traffic
  - command: traffic
    scenario: ../../data/commonroad/2018b/USA_US101-1_1_T-1.xml
    options: *traffic
  - command: traffic
    scenario: ../../data/commonroad/2018b/USA_US101-3_3_T-1.xml
    options: *traffic
  - command: traffic
    scenario: ../../data/commonroad/2020a/BEL_Nivelles-18_2_T-1.xml
    options: {<<: *traffic, trajectory: plans/BEL_Nivelles-18_2_T-1.csv}
  - command: traffic
    scenario: ../../data/commonroad/2020a/DEU_Guetersloh-36_1_T-1.xml
    options: {<<: *traffic, trajectory: plans/DEU_Guetersloh-36_1_T-1.csv}
  - command: traffic
    scenario: ../../data/commonroad/2020a/DEU_Moelln-7_1_T-1.xml
    options: {<<: *traffic, trajectory: plans/DEU_Moelln-7_1_T-1.csv}
  - command: traffic
    scenario: ../../data/commonroad/2020a/FRA_Anglet-1_1_T-1.xml
    options: {<<: *traffic, trajectory: plans/FRA_Anglet-1_1_T-1.csv}
  - command: traffic
    scenario: ../../data/commonroad/2020a/USA_Peach-3_1_T-1.xml
    options: *traffic
  - command: traffic
    scenario: ../../data/commonroad/2020a/USA_US101-1_1_T-1.xml
    options: *traffic
