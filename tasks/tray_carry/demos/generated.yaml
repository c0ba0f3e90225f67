task: tasks/tray_carry.yaml
first_seed: 4000
count: 8
seeds:
  demo_00.csv: 4000
  demo_01.csv: 4001
  demo_02.csv: 4002
  demo_03.csv: 4003
  demo_04.csv: 4004
  demo_05.csv: 4005
  demo_06.csv: 4006
  demo_07.csv: 4007
sparta_bt: 0.1.0
