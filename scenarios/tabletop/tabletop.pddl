;; tabletop: one arm, cubes that rest on supports (the table, pads, a tray, another cube).
;; A cube can be picked when nothing rests on it; it can be placed on a support that is clear.
(define (domain tabletop)
  (:requirements :strips)
  (:predicates (on ?x ?y) (clear ?x) (cube ?x) (arm-empty) (holding ?x))

  (:action pick
    :parameters (?c ?from)
    :precondition (and (cube ?c) (on ?c ?from) (clear ?c) (arm-empty))
    :effect (and (holding ?c) (clear ?from)
                 (not (on ?c ?from)) (not (clear ?c)) (not (arm-empty))))

  (:action place
    :parameters (?c ?to)
    :precondition (and (holding ?c) (clear ?to))
    :effect (and (on ?c ?to) (clear ?c) (arm-empty)
                 (not (holding ?c)) (not (clear ?to))))
)
