task: tasks/pour.yaml
first_seed: 6000
count: 8
seeds:
  demo_00.csv: 6000
  demo_01.csv: 6001
  demo_02.csv: 6002
  demo_03.csv: 6003
  demo_04.csv: 6004
  demo_05.csv: 6005
  demo_06.csv: 6006
  demo_07.csv: 6007
sparta_bt: 0.1.0
