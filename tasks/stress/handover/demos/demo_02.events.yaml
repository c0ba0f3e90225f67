events:
  - {"type": "add", "objects": ["box"], "to": "right_hand", "t": 2.0}
  - {"type": "merge", "manipulators": ["left_hand", "right_hand"], "t": 4.15}
  - {"type": "split", "manipulators": ["left_hand", "right_hand"], "t": 4.4}
  - {"type": "add", "objects": ["box"], "to": "world", "t": 6.55}
