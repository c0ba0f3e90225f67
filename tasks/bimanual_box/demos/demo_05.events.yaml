events:
  - {"type": "add", "objects": ["box"], "to": "left_hand", "t": 4.75}
  - {"type": "merge", "manipulators": ["left_hand", "right_hand"], "t": 8.15}
  - {"type": "split", "manipulators": ["left_hand", "right_hand"], "t": 13.3}
  - {"type": "add", "objects": ["box"], "to": "world", "t": 13.85}
