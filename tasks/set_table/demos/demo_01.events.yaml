events:
  - {"type": "add", "objects": ["clutter_2"], "to": "right_hand", "t": 5.35}
  - {"type": "add", "objects": ["clutter_2"], "to": "world", "t": 8.75}
  - {"type": "add", "objects": ["plate"], "to": "right_hand", "t": 13.0}
  - {"type": "add", "objects": ["plate"], "to": "world", "t": 19.1}
  - {"type": "add", "objects": ["fork"], "to": "right_hand", "t": 23.75}
  - {"type": "add", "objects": ["fork"], "to": "world", "t": 28.65}
  - {"type": "add", "objects": ["knife"], "to": "right_hand", "t": 32.55}
  - {"type": "add", "objects": ["knife"], "to": "world", "t": 36.5}
