task: tasks/set_table.yaml
first_seed: 3000
count: 8
seeds:
  demo_00.csv: 3000
  demo_01.csv: 3001
  demo_02.csv: 3002
  demo_03.csv: 3003
  demo_04.csv: 3004
  demo_05.csv: 3005
  demo_06.csv: 3006
  demo_07.csv: 3007
sparta_bt: 0.1.0
