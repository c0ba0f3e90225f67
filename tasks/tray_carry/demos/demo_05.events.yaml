events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 8.15}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 11.85}
  - {"type": "add", "objects": ["cup", "tray"], "to": "right_hand", "t": 17.35}
  - {"type": "add", "objects": ["cup", "tray"], "to": "world", "t": 24.0}
