events:
  - {"type": "add", "objects": ["baton"], "to": "right_hand", "t": 4.05}
  - {"type": "merge", "manipulators": ["left_hand", "right_hand"], "t": 11.85}
  - {"type": "split", "manipulators": ["left_hand", "right_hand"], "t": 12.7}
  - {"type": "add", "objects": ["baton"], "to": "world", "t": 20.05}
