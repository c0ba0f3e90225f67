events:
  - {"type": "add", "objects": ["cup", "tray"], "to": "right_hand", "t": 4.2}
  - {"type": "add", "objects": ["cup", "tray"], "to": "world", "t": 9.45}
