events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 5.05}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 9.35}
  - {"type": "add", "objects": ["cup", "tray"], "to": "right_hand", "t": 15.05}
  - {"type": "add", "objects": ["cup", "tray"], "to": "world", "t": 20.95}
