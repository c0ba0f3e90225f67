events:
  - {"type": "add", "objects": ["box"], "to": "right_hand", "t": 1.6}
  - {"type": "merge", "manipulators": ["left_hand", "right_hand"], "t": 3.866667}
  - {"type": "split", "manipulators": ["left_hand", "right_hand"], "t": 4.166667}
  - {"type": "add", "objects": ["box"], "to": "world", "t": 6.6}
