"""What a robot walks on: the six terrains (:mod:`.terrains`), applying them
at run time with the ground camera (:mod:`.ground`), and the deformable
layers' resistance to the feet inside them (:mod:`.resistance`). MORF's
conditions use them; a Gymnasium body walks on its own floor."""
