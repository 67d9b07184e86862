; Visit every room of rooms.map, starting in a; two doors may open shortcuts.
(define (problem rooms)
  (:domain gridworld)
  (:objects a b c d e - place door1 door2 door3 - door)
  (:init (at a) (= (total-cost) 0))
  (:goal (and (visited b) (visited c) (visited d) (visited e)))
  (:metric minimize (total-cost)))
