# A mixed batch of fast jobs: every CommonRoad scenario with a short horizon (as commonroad.yaml),
# small synthesis, reach, identification and MPC jobs of examples/ (docs/batch.md).
#   safeset batch examples/batch/examples.yaml --out out/examples
x-options: &traffic {steps: 2, horizon: 5, algorithm: both}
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
  - command: synth
    spec: ../double_integrator_ct/alg3.1.yaml
  - command: synth
    spec: ../double_integrator_ct/alg3.3.yaml
  - command: synth
    glob: ../double_integrator_dt/cop3.23_*.yaml
  - command: synth
    spec: ../msd_chain/msd_2_alg3.3.yaml
  - command: reach
    spec: ../msd_chain_2.yaml
    options: {steps: 20}
  - command: reach
    spec: ../double_integrator_ct.yaml
    options: {steps: 10, max_generators: 4}
  - command: identify
    data: ../identification/msd_2d.csv
    options: {method: box, dt: 0.1, template: ../identification/msd_2d_template.yaml}
  - command: mpc
    spec: ../mpc/double_integrator_dt.yaml
    options: {runs: 2, steps: 10}
