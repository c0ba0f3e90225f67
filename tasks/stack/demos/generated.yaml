task: tasks/stack.yaml
first_seed: 2000
count: 8
seeds:
  demo_00.csv: 2000
  demo_01.csv: 2001
  demo_02.csv: 2002
  demo_03.csv: 2003
  demo_04.csv: 2004
  demo_05.csv: 2005
  demo_06.csv: 2006
  demo_07.csv: 2007
sparta_bt: 0.1.0
