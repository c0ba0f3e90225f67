task: tasks/handover.yaml
first_seed: 7000
count: 8
seeds:
  demo_00.csv: 7000
  demo_01.csv: 7001
  demo_02.csv: 7002
  demo_03.csv: 7003
  demo_04.csv: 7004
  demo_05.csv: 7005
  demo_06.csv: 7006
  demo_07.csv: 7007
sparta_bt: 0.1.0
