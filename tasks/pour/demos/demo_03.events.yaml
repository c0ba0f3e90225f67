events:
  - {"type": "add", "objects": ["cup"], "to": "right_hand", "t": 4.45}
  - {"type": "add", "objects": ["cup"], "to": "world", "t": 16.95}
