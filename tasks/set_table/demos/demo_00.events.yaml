events:
  - {"type": "add", "objects": ["plate"], "to": "right_hand", "t": 4.15}
  - {"type": "add", "objects": ["plate"], "to": "world", "t": 8.7}
  - {"type": "add", "objects": ["fork"], "to": "right_hand", "t": 12.5}
  - {"type": "add", "objects": ["fork"], "to": "world", "t": 17.95}
  - {"type": "add", "objects": ["knife"], "to": "right_hand", "t": 22.0}
  - {"type": "add", "objects": ["knife"], "to": "world", "t": 26.4}
