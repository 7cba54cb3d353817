# Paper 2's 12 NYU Depth v2 classes: id = position in the list, 0 = unknown / unlabelled.
# `raw`: the dataset object names (NYU-40 and the synthetic scenes' own) each class takes.
name: nyu12
classes:
  # every NYU-40 class paper 2 does not keep is named here, so none is silently unmapped
  # (docs/classes.md: each NYU-40 id, where it goes and why)
  - {name: unknown, color: [0, 0, 0], raw: [unlabeled, unlabelled, void, other, pillow, cushion, plant, vase, box, book, books, lamp, bag, bottle, cup, sofa, person, door, curtain, rug, dresser, nightstand, night stand, counter, mirror, clothes, refridgerator, refrigerator, paper, towel, shower curtain, whiteboard, toilet, sink, bathtub, otherstructure, otherfurniture, otherprop]}
  - {name: wall, color: [174, 199, 232], raw: [wall]}
  - {name: floor, color: [152, 223, 138], raw: [floor, floor mat]}
  - {name: cabinet, color: [31, 119, 180], raw: [cabinet, kitchen cabinet]}
  - {name: bed, color: [255, 187, 120], raw: [bed]}
  - {name: chair, color: [188, 189, 34], raw: [chair]}
  - {name: table, color: [140, 86, 75], raw: [table, desk]}
  - {name: window, color: [255, 152, 150], raw: [window]}
  - {name: bookshelf, color: [214, 39, 40], raw: [bookshelf, bookcase, shelves, shelf]}
  - {name: picture, color: [197, 176, 213], raw: [picture, painting, poster]}
  - {name: blinds, color: [148, 103, 189], raw: [blinds]}
  - {name: ceiling, color: [196, 156, 148], raw: [ceiling]}
  - {name: tv, color: [23, 190, 207], raw: [tv, television, monitor]}
