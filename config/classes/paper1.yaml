# Paper 1's 11 classes (Reza et al.): id = position in the list, 0 = unknown / unlabelled.
# `raw` lists the dataset object names (synthetic scenes, SUN3D LabelMe, NYU v2) that map here.
name: paper1
classes:
  - {name: unknown, color: [0, 0, 0], raw: [unlabeled, unlabelled, void, other, person]}
  - {name: bed, color: [0, 0, 255], raw: [bed, bunk bed]}
  - {name: ceiling, color: [233, 89, 48], raw: [ceiling]}
  - {name: chair, color: [0, 218, 0], raw: [chair, stool, office chair, armchair]}
  - {name: floor, color: [149, 0, 240], raw: [floor, rug, carpet, floor mat]}
  - {name: furniture, color: [222, 241, 24], raw: [cabinet, bookshelf, shelves, shelf, dresser, nightstand, night stand, sofa, couch, counter, drawer, wardrobe, bookcase, kitchen cabinet]}
  - {name: objects, color: [255, 206, 206], raw: [pillow, cushion, box, book, books, tv, television, monitor, lamp, bag, bottle, cup, clothes, towel, paper, laptop, computer, keyboard, plant, bowl, vase]}
  - {name: picture, color: [0, 224, 229], raw: [picture, painting, poster, photo, frame]}
  - {name: table, color: [106, 136, 204], raw: [table, desk, coffee table, dining table, side table]}
  - {name: wall, color: [117, 29, 41], raw: [wall, door, whiteboard, board]}
  - {name: window, color: [240, 35, 235], raw: [window, blinds, curtain]}
