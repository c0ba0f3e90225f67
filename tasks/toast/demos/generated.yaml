task: tasks/toast.yaml
first_seed: 1000
count: 8
seeds:
  demo_00.csv: 1000
  demo_01.csv: 1001
  demo_02.csv: 1002
  demo_03.csv: 1003
  demo_04.csv: 1004
  demo_05.csv: 1005
  demo_06.csv: 1006
  demo_07.csv: 1007
sparta_bt: 0.1.0
