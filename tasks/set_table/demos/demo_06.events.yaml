events:
  - {"type": "add", "objects": ["plate"], "to": "right_hand", "t": 4.4}
  - {"type": "add", "objects": ["plate"], "to": "world", "t": 9.7}
  - {"type": "add", "objects": ["fork"], "to": "right_hand", "t": 13.9}
  - {"type": "add", "objects": ["fork"], "to": "world", "t": 18.45}
  - {"type": "add", "objects": ["knife"], "to": "right_hand", "t": 22.75}
  - {"type": "add", "objects": ["knife"], "to": "world", "t": 26.9}
