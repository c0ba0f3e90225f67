events:
  - {"type": "add", "objects": ["clutter_1"], "to": "right_hand", "t": 6.45}
  - {"type": "add", "objects": ["clutter_1"], "to": "world", "t": 10.95}
  - {"type": "add", "objects": ["plate"], "to": "right_hand", "t": 15.6}
  - {"type": "add", "objects": ["plate"], "to": "world", "t": 21.05}
  - {"type": "add", "objects": ["fork"], "to": "right_hand", "t": 25.4}
  - {"type": "add", "objects": ["fork"], "to": "world", "t": 30.95}
  - {"type": "add", "objects": ["knife"], "to": "right_hand", "t": 35.2}
  - {"type": "add", "objects": ["knife"], "to": "world", "t": 39.8}
