events:
  - {"type": "add", "objects": ["clutter_2"], "to": "right_hand", "t": 5.1}
  - {"type": "add", "objects": ["clutter_2"], "to": "world", "t": 8.9}
  - {"type": "add", "objects": ["plate"], "to": "right_hand", "t": 14.75}
  - {"type": "add", "objects": ["plate"], "to": "world", "t": 19.8}
  - {"type": "add", "objects": ["knife"], "to": "right_hand", "t": 24.1}
  - {"type": "add", "objects": ["knife"], "to": "world", "t": 29.6}
  - {"type": "add", "objects": ["fork"], "to": "right_hand", "t": 34.15}
  - {"type": "add", "objects": ["fork"], "to": "world", "t": 38.9}
