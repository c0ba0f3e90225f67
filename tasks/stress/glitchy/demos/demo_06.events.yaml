events:
  - {"type": "add", "objects": ["block"], "to": "right_hand", "t": 4.016667}
  - {"type": "add", "objects": ["block"], "to": "world", "t": 6.45}
