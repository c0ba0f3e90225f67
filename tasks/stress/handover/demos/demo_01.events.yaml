events:
  - {"type": "add", "objects": ["box"], "to": "right_hand", "t": 2.1}
  - {"type": "merge", "manipulators": ["left_hand", "right_hand"], "t": 4.8}
  - {"type": "split", "manipulators": ["left_hand", "right_hand"], "t": 5.35}
  - {"type": "add", "objects": ["box"], "to": "world", "t": 7.6}
