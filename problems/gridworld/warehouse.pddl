; Visit seven places of warehouse.map, starting at a; four doors can open shortcuts between rooms.
(define (problem warehouse)
  (:domain gridworld)
  (:objects a b c d e f g h - place door1 door2 door3 door4 - door)
  (:init (at a) (= (total-cost) 0))
  (:goal (and (visited b) (visited c) (visited d) (visited e) (visited f) (visited g) (visited h)))
  (:metric minimize (total-cost)))
