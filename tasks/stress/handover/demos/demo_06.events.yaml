events:
  - {"type": "add", "objects": ["box"], "to": "right_hand", "t": 1.55}
  - {"type": "merge", "manipulators": ["left_hand", "right_hand"], "t": 3.65}
  - {"type": "split", "manipulators": ["left_hand", "right_hand"], "t": 4.05}
  - {"type": "add", "objects": ["box"], "to": "world", "t": 6.8}
