; A walker on a grid map with doors. Where things are, and what is reachable, is not written here:
; the gridworld plugin (examples/gridworld) computes it from the map given with --world.
(define (domain gridworld)
  (:requirements :strips :typing :action-costs :semantic-attachments)
  (:types place door)
  (:predicates (at ?p - place) (visited ?p - place))
  (:functions (total-cost) - number)
  (:attached-predicates gridworld
    (reachable ?from ?to - place)           ; a path through floor and open doors
    (door-reachable ?p - place ?d - door))  ; a cell next to the door can be reached from ?p
  (:attached-effects gridworld
    (walk ?from ?to - place)                ; costs the length of a shortest path
    (open-door ?p - place ?d - door))       ; opens the door; costs the way there and back
  (:action walk
    :parameters (?from ?to - place)
    :precondition (and (at ?from) (reachable ?from ?to))
    :effect (and (not (at ?from)) (at ?to) (visited ?to) (walk ?from ?to)))
  (:action open
    :parameters (?p - place ?d - door)
    :precondition (and (at ?p) (door-reachable ?p ?d))
    :effect (and (open-door ?p ?d) (increase (total-cost) 1))))
