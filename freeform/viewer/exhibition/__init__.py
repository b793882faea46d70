"""The exhibition: what is shown on the wall, and when.

``playlist`` lists the designs (files from a folder, or generated designs from seeds);
``schedule`` decides which design is on the wall, what is built next and when to switch.
"""
