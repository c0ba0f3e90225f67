events:
  - {"type": "add", "objects": ["baton"], "to": "right_hand", "t": 4.05}
  - {"type": "merge", "manipulators": ["left_hand", "right_hand"], "t": 11.8}
  - {"type": "split", "manipulators": ["left_hand", "right_hand"], "t": 12.65}
  - {"type": "add", "objects": ["baton"], "to": "world", "t": 19.95}
