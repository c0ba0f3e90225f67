events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 6.0}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 9.9}
  - {"type": "add", "objects": ["cup", "tray"], "to": "right_hand", "t": 14.7}
  - {"type": "add", "objects": ["cup", "tray"], "to": "world", "t": 20.25}
