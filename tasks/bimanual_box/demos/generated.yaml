task: tasks/bimanual_box.yaml
first_seed: 5000
count: 8
seeds:
  demo_00.csv: 5000
  demo_01.csv: 5001
  demo_02.csv: 5002
  demo_03.csv: 5003
  demo_04.csv: 5004
  demo_05.csv: 5005
  demo_06.csv: 5006
  demo_07.csv: 5007
sparta_bt: 0.1.0
