events:
  - {"type": "add", "objects": ["box"], "to": "right_hand", "t": 1.866667}
  - {"type": "merge", "manipulators": ["left_hand", "right_hand"], "t": 4.083333}
  - {"type": "split", "manipulators": ["left_hand", "right_hand"], "t": 4.616667}
  - {"type": "add", "objects": ["box"], "to": "world", "t": 7.083333}
